"""A new bag that is whole or absent: the recorder's writer in a hidden folder, renamed when done.

The bag is written by :class:`baja_control.recording.mcap_bag.BagWriter` (the one MCAP
writer of the project: chunk, data-section and summary CRCs, rosbag2 metadata, the
offered QoS per topic) into a hidden sibling folder ``.<name>.partial-<pid>`` whose file
already has its final name ``<name>.mcap``. :meth:`NewBag.commit` closes the writer (the
file synced, ``metadata.yaml`` written last) and renames the folder to ``out``. An error or
an interrupt (KeyboardInterrupt, SIGTERM turned into one) before the commit removes the
partial folder, which this module created (a failed write then names ``out`` and the
errno); a SIGKILL leaves it under its hidden ``.partial`` name without metadata.yaml, so
nothing that looks whole.
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path
from typing import Any

from baja_control.errors import FileFormatError
from baja_control.recording.mcap_bag import BagWriteError, BagWriter

#: The MCAP header's library field of the bags the desk tools write (not the recorder's: log
#: rotation and the recorder's parts never take them for a recording).
DESK_LIBRARY = "baja_sim.bag"
#: Chunk size [bytes of uncompressed records]: a damaged or unfinished chunk loses at most this much.
CHUNK_BYTES = 256 * 1024


class NewBag:
    """``with NewBag(out) as bag: cid = bag.writer.add_topic(...); bag.writer.write(...); bag.commit()``.

    ``folder`` is where extra files of the bag go before :meth:`commit`. Leaving the ``with``
    block without a commit (an exception, Ctrl-C) removes the partial folder.
    """

    def __init__(self, out: str | Path, **writer_options: Any) -> None:
        self.out = Path(out)
        if self.out.exists() or self.out.is_symlink():
            raise FileFormatError(f"'{self.out}' already exists; expected a new bag directory (nothing is overwritten)")
        from baja_sim.bag.workdir import refuse_inside_bag

        refuse_inside_bag(self.out.parent, "--out")  # a bag is never written into another bag
        self.out.parent.mkdir(parents=True, exist_ok=True)
        self.folder = self.out.parent / f".{self.out.name}.partial-{os.getpid()}"
        # BagWriter refuses an existing folder: a stale one of this pid is never reused
        options = {"max_buffer_bytes": CHUNK_BYTES, "max_buffer_age_s": 3600.0, "library": DESK_LIBRARY}
        self.writer = BagWriter(self.folder, file_stem=self.out.name, **{**options, **writer_options})
        self._done = False

    def commit(self) -> Path:
        """Close the writer (summary, fsync, metadata.yaml) and move the folder to ``out``; return ``out``."""
        self.writer.close()
        if self.out.exists() or self.out.is_symlink():  # appeared while we were writing: keep ours aside
            raise FileFormatError(
                f"'{self.out}' appeared while the bag was written; the bag is left in '{self.folder}'"
            )
        os.rename(self.folder, self.out)
        self._done = True
        return self.out

    def abort(self) -> None:
        """Remove the partial folder (this writer made it and everything in it)."""
        if self._done:
            return
        self._done = True
        try:
            self.writer.abandon()
        finally:
            shutil.rmtree(self.folder, ignore_errors=True)

    def __enter__(self) -> NewBag:
        return self

    def __exit__(self, exc_type: object, exc: BaseException | None, tb: object) -> None:
        self.abort()
        if isinstance(exc, BagWriteError) and exc.errno is not None:
            # the staging folder is gone: the error names the bag the user asked for
            raise OSError(exc.errno, os.strerror(exc.errno), str(self.out)) from None
