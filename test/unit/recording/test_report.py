"""recorder_report.yaml: written atomically, read back with its totals, malformed files refused."""

from __future__ import annotations

import pytest
import yaml

from baja_control.errors import FileFormatError
from baja_control.recording.report import REPORT_NAME, RecorderAccount, TopicAccount, read_report, write_report


def _account() -> RecorderAccount:
    return RecorderAccount(
        topics={
            "/sensors/suspension": TopicAccount(
                kind="sensor", messages=1799, lost_events=0, sequence_gaps=202, first_receive_ns=5, last_receive_ns=9
            ),
            "/control/damper_current": TopicAccount(kind="command", messages=10, lost_events=3, sequence_gaps=1),
            "/clock": TopicAccount(kind="clock", messages=50, lost_events=7),
            "/diagnostics": TopicAccount(kind="status"),
        },
        flushes=4,
        max_queue_length=109,
    )


def test_report_round_trip_and_totals(tmp_path):
    write_report(tmp_path, _account())
    report = read_report(tmp_path)
    # a loss counts once when both witnesses saw it (max), the clock apart
    assert report["lost_total"] == 202 + 3 and report["lost_clock"] == 7
    assert report["messages_total"] == 1799 + 10 + 50
    assert report["topics"]["/sensors/suspension"] == {
        "kind": "sensor",
        "messages": 1799,
        "lost": 202,
        "lost_events": 0,
        "sequence_gaps": 202,
        "first_receive_ns": 5,
        "last_receive_ns": 9,
    }
    assert report["topics"]["/diagnostics"]["first_receive_ns"] is None
    assert list(report["topics"]) == list(_account().topics)  # subscription order kept
    assert (report["flushes"], report["max_queue_length"]) == (4, 109)
    assert sorted(p.name for p in tmp_path.iterdir()) == [REPORT_NAME]  # no temp file left


@pytest.mark.parametrize(
    "text, match",
    [
        (None, "cannot read"),
        ("recorder_report: [1, 2", "not valid YAML"),
        ("something_else: {}", "version 1"),
        ("recorder_report: {version: 1, messages_total: 3, lost_total: -1}", "lost_total"),
        ("recorder_report: {version: 1, messages_total: x, lost_total: 0}", "messages_total"),
    ],
)
def test_a_bad_report_is_a_one_line_error_naming_the_file(tmp_path, text, match):
    if text is not None:
        (tmp_path / REPORT_NAME).write_text(text)
    with pytest.raises(FileFormatError, match=match) as err:
        read_report(tmp_path)
    assert str(tmp_path / REPORT_NAME) in str(err.value) and "\n" not in str(err.value)


def test_report_is_plain_yaml(tmp_path):
    path = write_report(tmp_path, _account())
    assert yaml.safe_load(path.read_text())["recorder_report"]["bag"] == str(tmp_path.resolve())


def test_the_report_carries_the_processs_memory_settings(tmp_path):
    from baja_control.nodes.realtime import RealtimeState, diagnostic_values

    # what the recorder puts there at close: the same key/values the other car processes
    # publish on /diagnostics (a failed lock keeps its reason)
    state = RealtimeState()
    state.lock_requested, state.lock_error, state.frozen = True, "mlockall: errno 12 (ENOMEM)", True
    acc = _account()
    acc.realtime = diagnostic_values(state)
    report = read_report(write_report(tmp_path, acc).parent)
    assert report["realtime"] == {
        "memory_locked": "false",
        "memory_lock_error": "mlockall: errno 12 (ENOMEM)",
        "gc_frozen": "true",
    }
