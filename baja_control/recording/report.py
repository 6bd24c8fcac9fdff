"""The recorder's account of a run: ``recorder_report.yaml`` beside the bag's metadata.yaml.

Format (YAML, one top-level key)::

    recorder_report:
      version: 1
      bag: /abs/path/to/bag          # the bag folder
      complete: true                 # false: the bag ended early (no metadata.yaml; see incomplete_reason)
      incomplete_reason: null        # why not complete: the write error, one line naming the file and errno
      write_errors: 0                # bag writes that failed (the first ends the recording)
      messages_total: 6003           # messages written to the bag
      lost_total: 0                  # messages lost on every topic but the clock (see below)
      lost_clock: 0                  # /clock samples lost (best effort by design; not in lost_total)
      flushes: 13                    # MCAP chunk writes
      max_queue_length: 41           # most messages waiting for the writer thread at once
      realtime:                      # the recorder process's memory settings (as the other car
        memory_locked: "true"        #   processes report them on /diagnostics, which the recorder
        memory_lock_error: ""        #   does not: its own status would be recorded into its bag):
        gc_frozen: "true"            #   "true"/"false"/"not requested", the lock's error, the freeze
      topics:                        # every topic subscribed, in subscription order
        /sensors/suspension:
          kind: sensor               # the topic's QoS kind (baja_control.graph.topics)
          messages: 2001
          lost: 0                    # max(lost_events, sequence_gaps)
          lost_events: 0             # reported by the middleware (message_lost events)
          sequence_gaps: 0           # publication sequence numbers skipped (single-publisher topics)
          first_receive_ns: 1000000  # receive time on the recorder's clock, null when none
          last_receive_ns: 20000000000

Two witnesses of a loss, because neither sees all: Fast DDS (this build) does
not always report the samples a frozen reliable reader missed when the
publisher's KEEP_LAST history overflowed (measured: reported in some runs,
nothing in others), and sequence numbers are per publisher while the recorder
sees no publisher id, so gaps are counted only on a topic with one publisher (a
step back in the sequence marks a second one and ends the counting there).
Written atomically at close, after metadata.yaml (or, when a write failed, instead of it).
Its room is reserved when the bag starts (:func:`reserve_report`: the temporary file,
allocated ``REPORT_RESERVE_BYTES``), and the report is written into that room, so a full disk
still gets the report that says so.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from baja_control.atomic import fsync_dir, write_text_atomic
from baja_control.errors import FileFormatError

REPORT_NAME = "recorder_report.yaml"
REPORT_RESERVE_BYTES = 64 * 1024  # room kept for the report from the start [B] (~0.3 kB per topic)
REPORT_VERSION = 1
UNCOUNTED_KINDS = ("clock",)  # best effort by design: a lost clock tick leaves no gap in the record


@dataclass
class TopicAccount:
    """What the recorder saw of one topic; receive times [ns] on the recorder's clock."""

    kind: str = ""
    messages: int = 0
    lost_events: int = 0
    sequence_gaps: int = 0
    first_receive_ns: int | None = None
    last_receive_ns: int | None = None

    @property
    def lost(self) -> int:
        return max(self.lost_events, self.sequence_gaps)


@dataclass
class RecorderAccount:
    topics: dict[str, TopicAccount] = field(default_factory=dict)
    flushes: int = 0
    max_queue_length: int = 0
    write_errors: int = 0
    write_error: str = ""  # the first failed write, one line ('' while every write succeeded)
    #: the process's memory settings (baja_control.nodes.realtime.diagnostic_values), {} if unknown
    realtime: dict[str, str] = field(default_factory=dict)

    @property
    def complete(self) -> bool:
        return not self.write_error

    @property
    def lost_total(self) -> int:
        return sum(t.lost for t in self.topics.values() if t.kind not in UNCOUNTED_KINDS)

    @property
    def lost_clock(self) -> int:
        return sum(t.lost for t in self.topics.values() if t.kind in UNCOUNTED_KINDS)

    @property
    def messages_total(self) -> int:
        return sum(t.messages for t in self.topics.values())

    def to_mapping(self, bag: Path) -> dict[str, Any]:
        return {
            "recorder_report": {
                "version": REPORT_VERSION,
                "bag": str(Path(bag).resolve()),
                "complete": self.complete,
                "incomplete_reason": self.write_error or None,
                "write_errors": self.write_errors,
                "messages_total": self.messages_total,
                "lost_total": self.lost_total,
                "lost_clock": self.lost_clock,
                "flushes": self.flushes,
                "max_queue_length": self.max_queue_length,
                "realtime": dict(self.realtime),
                "topics": {
                    name: {
                        "kind": t.kind,
                        "messages": t.messages,
                        "lost": t.lost,
                        "lost_events": t.lost_events,
                        "sequence_gaps": t.sequence_gaps,
                        "first_receive_ns": t.first_receive_ns,
                        "last_receive_ns": t.last_receive_ns,
                    }
                    for name, t in self.topics.items()
                },
            }
        }


def _reserved(bag: Path) -> Path:
    return Path(bag) / f".{REPORT_NAME}.tmp"  # a temporary name of the report (atomic.is_temp_of)


def reserve_report(bag: Path) -> None:
    """Allocate the report's room now (the temporary file), while the disk has it."""
    fd = os.open(_reserved(bag), os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_CLOEXEC, 0o644)
    try:
        os.posix_fallocate(fd, 0, REPORT_RESERVE_BYTES)
    finally:
        os.close(fd)


def write_report(bag: Path, account: RecorderAccount) -> Path:
    """Write ``<bag>/recorder_report.yaml`` atomically (into the room reserve_report kept, if
    any: no new space needed); its path."""
    import yaml

    path = Path(bag) / REPORT_NAME
    text = yaml.safe_dump(account.to_mapping(bag), sort_keys=False).encode("utf-8")
    tmp = _reserved(bag)
    if not tmp.is_file() or tmp.is_symlink() or len(text) > tmp.stat().st_size:
        write_text_atomic(path, text.decode("utf-8"), force=True)
        return path
    fd = os.open(tmp, os.O_WRONLY | os.O_NOFOLLOW | os.O_CLOEXEC)
    try:
        os.write(fd, text)  # over the allocated blocks: nothing new to allocate
        os.ftruncate(fd, len(text))
        os.fsync(fd)
    finally:
        os.close(fd)
    os.replace(tmp, path)
    fsync_dir(path.parent)
    return path


def read_report(bag: Path) -> dict[str, Any]:
    """The ``recorder_report`` mapping of ``bag`` (FileFormatError naming the file when absent or malformed)."""

    path = Path(bag) / REPORT_NAME
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise FileFormatError(f"{path}: cannot read the recorder report ({exc.strerror})") from None
    try:
        from baja_control.safe_yaml import load_text

        body = load_text(text, str(path), error=FileFormatError)
    except FileFormatError as exc:
        raise FileFormatError(f"{path}: not a recorder report ({exc})") from None
    report = body.get("recorder_report") if isinstance(body, dict) else None
    if not isinstance(report, dict) or report.get("version") != REPORT_VERSION:
        raise FileFormatError(f"{path}: expected a 'recorder_report' mapping with version {REPORT_VERSION}")
    for key in ("messages_total", "lost_total"):
        if not isinstance(report.get(key), int) or report[key] < 0:
            raise FileFormatError(f"{path}: field '{key}' is {report.get(key)!r}; expected an integer >= 0")
    return report
