"""The damper driver's and its board's figures of a graph run with ``--hardware-sim``, from the bag.

The scenario's span is that of the nominal ``control/damper_current`` commands (first to
last, by the recorder's receive time; messages logged strictly between them: on sim time
the recorder's clock stands still before the first sample and after the last, and what it
logs then carries those times): after it the commands stop, so the driver goes
COMMAND_STALE (a fail-safe entry, as it must), which says nothing about the run. Within
the span, from ``damper/feedback``:

- ``feedback_messages``, ``feedback_rate_hz`` (per second of the recorder's clock: sim time
  in lockstep, where the board still runs in real time);
- ``state_at_end`` and ``failsafe_entries`` of the last feedback in the span (the driver's
  counter since its start; it counts only departures from OK), ``states`` (messages per
  driver state);
- ``mean_abs_current_error_a`` and ``max_abs_current_error_a``: |measured - commanded| over
  the four coils of every feedback in state OK (the board's first-order lag shows in it);
- the board link's counters at the span's end (lost, bad-checksum frames, send errors);
- ``state_after_stop``: the driver's state in the bag's last feedback.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from baja_control.drivers.damper_can import DriverState

#: The driver's feedback and the damper controller's commands (relative names).
FEEDBACK = "damper/feedback"
COMMANDS = "control/damper_current"


def _state_name(value: int) -> str:
    try:
        return DriverState(value).name
    except ValueError:
        return f"unknown state {value}"


def board_figures(bag: str | Path, namespace: str = "") -> dict[str, Any]:
    """The figures of the module docstring; ``{"feedback_messages": 0}`` without feedback."""
    from baja_sim.bag.reader import read_messages

    ns = f"/{namespace.strip('/')}" if namespace.strip("/") else ""
    feedback = list(read_messages(bag, [f"{ns}/{FEEDBACK}"]))
    if not feedback:
        return {"feedback_messages": 0, "feedback_messages_in_bag": 0}
    nominal = [m.log_time_ns for m in read_messages(bag, [f"{ns}/{COMMANDS}"]) if int(m.msg.failsafe_state) == 0]
    t0, t1 = (nominal[0], nominal[-1]) if nominal else (feedback[0].log_time_ns, feedback[-1].log_time_ns)
    inside = [m.msg for m in feedback if t0 < m.log_time_ns < t1]
    times = np.array([m.log_time_ns for m in feedback if t0 < m.log_time_ns < t1], dtype=float) * 1e-9
    out: dict[str, Any] = {
        "feedback_messages": len(inside),
        "feedback_messages_in_bag": len(feedback),
        "span_s": float((t1 - t0) * 1e-9),
        "feedback_rate_hz": float((len(times) - 1) / (times[-1] - times[0])) if len(times) > 1 else 0.0,
        "state_after_stop": _state_name(int(feedback[-1].msg.state)),
    }
    if not inside:
        return out
    last = inside[-1]
    states: dict[str, int] = {}
    for msg in inside:
        name = _state_name(int(msg.state))
        states[name] = states.get(name, 0) + 1
    ok = [msg for msg in inside if int(msg.state) == DriverState.OK]
    error = (
        np.abs(
            np.array([msg.measured_current_a for msg in ok], dtype=float)
            - np.array([msg.commanded_current_a for msg in ok], dtype=float)
        )
        if ok
        else np.zeros((0, 4))
    )
    out.update(
        {
            "state_at_end": _state_name(int(last.state)),
            "reason_at_end": str(last.reason),
            "failsafe_entries": int(last.failsafe_entries),
            "states": states,
            "mean_abs_current_error_a": float(error.mean()) if error.size else None,
            "max_abs_current_error_a": float(error.max()) if error.size else None,
            "lost_frames": int(last.lost_frames),
            "bad_checksum_frames": int(last.bad_checksum_frames),
            "send_errors": int(last.send_errors),
            "frames_sent": int(last.frames_sent),
        }
    )
    return out
