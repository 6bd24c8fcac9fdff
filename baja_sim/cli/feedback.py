"""What a command says on stderr while it works: the kernel-compilation notice and stage lines.

The model's numba kernels are compiled on their first use and cached (``NUMBA_CACHE_DIR``);
a cold cache makes the first ``baja ride`` silent for half a minute. :func:`compile_notice`
listens to numba's own ``numba:compile`` event, which fires only when a kernel is really
compiled (a kernel loaded from the cache does not fire it), and prints one line if the command
is still running :data:`NOTICE_DELAY_S` after the first compilation began. A warm cache
therefore never prints it, and it goes to stderr, never into ``--json`` output.

``--quiet`` (``args.quiet``) silences the notice, the stage lines (:func:`stage_printer`) and
the progress bars (:mod:`baja_sim.progress`); results and errors are printed regardless.
"""

from __future__ import annotations

import sys
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any, TextIO

#: Commands whose work runs the model's numba kernels in this process.
KERNEL_COMMANDS: frozenset[str] = frozenset(
    {"ride", "handling", "quarter-car", "sweep", "calibrate", "report", "damper", "tyre"}
)
#: How long a compilation runs before the notice is printed [s]: a single small kernel
#: compiles in less, and a notice for it would be noise.
NOTICE_DELAY_S = 1.0
#: What a cold cache costs, quoted in the notice [s]: the first ``baja ride`` took 24 s on an
#: idle machine and 22 s of CPU (36 to 72 s of wall time on 2 cores shared with other runs),
#: against 3 to 4 s once the cache was filled.
COMPILE_ESTIMATE_S = 30


def notice_text(estimate_s: float = COMPILE_ESTIMATE_S) -> str:
    return f"compiling the model's kernels (first run only, about {estimate_s:g} s)..."


@contextmanager
def compile_notice(
    enabled: bool = True, stream: TextIO | None = None, delay_s: float = NOTICE_DELAY_S
) -> Iterator[None]:
    """Print :func:`notice_text` once on ``stream`` (stderr) when numba compiles a kernel and
    the body has not finished ``delay_s`` after the first compilation began."""
    if not enabled:
        yield
        return
    from numba.core import event

    out = stream or sys.stderr
    done = threading.Event()

    def notify() -> None:
        if not done.is_set():
            print(notice_text(), file=out, flush=True)

    timer = threading.Timer(delay_s, notify)
    timer.daemon = True

    class _FirstCompile(event.Listener):
        started = False

        def on_start(self, ev: Any) -> None:
            if not self.started:
                self.started = True
                timer.start()

        def on_end(self, ev: Any) -> None:
            pass

    try:
        with event.install_listener("numba:compile", _FirstCompile()):
            yield
    finally:
        done.set()
        timer.cancel()


def wants_notice(args: Any) -> bool:
    """The compile notice for this command line: a kernel command without ``--quiet``."""
    return getattr(args, "command", None) in KERNEL_COMMANDS and not getattr(args, "quiet", False)


def stage_printer(args: Any, prefix: str) -> Callable[[str], None]:
    """``say(text)``: ``prefix: text`` on stderr, or nothing with ``--quiet``."""
    if getattr(args, "quiet", False):
        return lambda text: None
    return lambda text: print(f"{prefix}: {text}", file=sys.stderr, flush=True)
