"""Progress of long work on stderr: a bar on a terminal, a plain line now and then elsewhere.

On an interactive terminal (stderr is a TTY) :func:`progress_bar` is a tqdm bar redrawn in
place. Anywhere else (a pipe, a CI log, ``2> file``) a redrawn bar would be hundreds of
carriage returns in one line, so the same calls print a plain line instead: ``sweep: 12/40 pt
(30 %)``, at most one per :data:`PLAIN_INTERVAL_S` and one at the end. ``enabled=False``
(``--quiet``) prints nothing. Results and errors never go through here.
"""

from __future__ import annotations

import sys
import time
from typing import Any, TextIO

#: Shortest time between two plain progress lines [s] (a log gets a line every half minute).
PLAIN_INTERVAL_S = 30.0


class PlainProgress:
    """The tqdm calls the project uses (``update``, ``close``, ``n``, ``total``) as plain lines."""

    def __init__(
        self,
        total: float,
        desc: str,
        unit: str = "",
        initial: float = 0,
        stream: TextIO | None = None,
        interval_s: float = PLAIN_INTERVAL_S,
        clock: Any = time.monotonic,
    ) -> None:
        self.total, self.desc, self.unit, self.n = total, desc, unit, initial
        self.stream = stream or sys.stderr
        self.interval_s, self.clock = interval_s, clock
        self._last = clock()
        self._closed = False

    def line(self) -> str:
        """``desc: n/total unit (pct %)``."""
        unit = f" {self.unit}" if self.unit else ""
        pct = f" ({100.0 * self.n / self.total:.0f} %)" if self.total > 0 else ""
        return f"{self.desc}: {self.n:g}/{self.total:g}{unit}{pct}"

    def _print(self) -> None:
        print(self.line(), file=self.stream, flush=True)
        self._last = self.clock()

    def update(self, k: float = 1) -> None:
        self.n += k
        if self.clock() - self._last >= self.interval_s:
            self._print()

    def close(self) -> None:
        if not self._closed:
            self._closed = True
            self._print()


class NoProgress:
    """Progress that prints nothing (``--quiet``); counts, so callers may still read ``n``."""

    def __init__(self, total: float = 0, initial: float = 0) -> None:
        self.total, self.n = total, initial

    def update(self, k: float = 1) -> None:
        self.n += k

    def close(self) -> None:
        pass


def progress_bar(
    total: float, desc: str, unit: str = "", enabled: bool = True, initial: float = 0, stream: TextIO | None = None
) -> Any:
    """A tqdm bar on a terminal, :class:`PlainProgress` elsewhere, :class:`NoProgress` when not
    ``enabled``; each has ``update(k)``, ``close()``, ``n`` and ``total``."""
    stream = stream or sys.stderr
    if not enabled:
        return NoProgress(total, initial)
    if stream.isatty():
        from tqdm import tqdm

        return tqdm(total=total, initial=initial, desc=desc, unit=unit or "it", file=stream)
    return PlainProgress(total, desc, unit, initial, stream)


def time_reporter(bar: Any) -> Any:
    """``report(t)`` that moves ``bar`` to ``t`` (a run's simulated time reached [s])."""

    def report(t: float) -> None:
        bar.update(min(float(t), float(bar.total)) - bar.n)

    return report
