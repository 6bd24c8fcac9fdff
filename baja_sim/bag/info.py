"""What a bag holds, for a person deciding what to do with it (``baja bag info``).

The bag's files and sizes, its time span, each topic with type, count, mean rate and the
reliability its publisher offered, the recorder's own account when the recorder wrote it
(complete or not, messages lost), and whether the integrity check passes. Nothing is decoded
but the bag's metadata, so it is quick on a long drive.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from baja_control.errors import BajaError, FileFormatError


@dataclass(frozen=True)
class TopicInfo:
    """One topic: name, message type, count, mean rate [Hz] over the bag and offered reliability."""

    name: str
    msgtype: str
    messages: int
    rate_hz: float | None  # (count - 1) / span; None when the bag spans no time or has one message
    reliability: str  # "reliable", "best_effort", or "unknown" (no offered QoS stored)


@dataclass(frozen=True)
class RecorderInfo:
    """The recorder's report beside the bag (``recorder_report.yaml``)."""

    complete: bool
    incomplete_reason: str | None
    messages_total: int
    lost_total: int


@dataclass(frozen=True)
class BagInfo:
    """A bag as ``baja bag info`` reports it; times in seconds, sizes in bytes."""

    path: str
    files: tuple[tuple[str, int], ...]  # (name, bytes) of every file in the bag folder
    start_s: float  # first message's log time [s] on the recorder's clock
    duration_s: float
    messages: int
    topics: tuple[TopicInfo, ...]
    recorder: RecorderInfo | None  # None: not written by the recorder (an imported bag)
    integrity: str  # "ok", or the integrity check's one line

    def to_dict(self) -> dict[str, Any]:
        from dataclasses import asdict

        return asdict(self)


def _reliability(ext: object) -> str:
    profiles = getattr(ext, "offered_qos_profiles", None) or []
    kinds = {str(getattr(getattr(p, "reliability", None), "name", "")).lower() for p in profiles}
    kinds.discard("")
    if not kinds:
        return "unknown"
    return "/".join(sorted(kinds))


def _recorder(bag: Path) -> RecorderInfo | None:
    from baja_control.recording.report import REPORT_NAME, read_report

    if not (bag / REPORT_NAME).is_file():
        return None
    report = read_report(bag)
    return RecorderInfo(
        complete=bool(report.get("complete")),
        incomplete_reason=report.get("incomplete_reason"),
        messages_total=int(report.get("messages_total") or 0),
        lost_total=int(report.get("lost_total") or 0),
    )


def bag_info(bag: str | Path) -> BagInfo:
    """:class:`BagInfo` of the bag folder ``bag``; FileFormatError when it is no readable bag."""
    from baja_sim.bag.integrity import check_bag
    from baja_sim.bag.reader import open_reader

    path = Path(bag)
    try:
        check_bag(path)
        integrity = "ok"
    except BajaError as exc:
        integrity = str(exc)
    try:
        reader = open_reader(path, check=False)
    except BajaError as exc:
        if integrity != "ok":
            raise FileFormatError(integrity) from None  # the check's line says more than rosbags'
        raise FileFormatError(f"{exc}; 'baja bag recover' rebuilds a bag from its complete chunks") from None
    try:
        span_s = reader.duration / 1e9 if reader.message_count else 0.0
        topics = tuple(
            TopicInfo(
                name=c.topic,
                msgtype=c.msgtype,
                messages=int(c.msgcount),
                rate_hz=((c.msgcount - 1) / span_s) if span_s > 0 and c.msgcount > 1 else None,
                reliability=_reliability(c.ext),
            )
            for c in reader.connections
        )
        start_s = reader.start_time / 1e9 if reader.message_count else 0.0
        messages = int(reader.message_count)
    finally:
        reader.close()
    files = tuple((p.name, p.stat().st_size) for p in sorted(path.iterdir()) if p.is_file())
    return BagInfo(
        path=str(path),
        files=files,
        start_s=start_s,
        duration_s=span_s,
        messages=messages,
        topics=topics,
        recorder=_recorder(path),
        integrity=integrity,
    )
