"""The lifecycle manager's bring-up when a service answer is lost (``Manager.bring`` on a
stand-in for rclpy): a lost ``get_state`` answer is asked again instead of sitting out the
whole timeout; a lost ``change_state`` answer is settled by the node's state (goal reached:
done, never sent twice; still in the start state: sent again); a node that never answers
ends in the timeout's message; a failed transition names the node's reason once."""

from __future__ import annotations

from types import SimpleNamespace
from typing import Any

import pytest

pytest.importorskip("lifecycle_msgs")

from baja_control.nodes import lifecycle_manager
from baja_control.nodes.lifecycle_manager import ATTEMPT_S, Manager


class _Future:
    def __init__(self, answer: Any) -> None:
        self.answer = answer

    def done(self) -> bool:
        return self.answer is not None

    def result(self) -> Any:
        return self.answer


class _Node:
    """The managed node: its state, and which requests get their answer lost."""

    def __init__(self, lose: dict[str, int], fail_configure: bool = False) -> None:
        self.label = "unconfigured"
        self.lose = dict(lose)  # service -> how many of its next answers are lost
        self.fail_configure = fail_configure
        self.changes: list[int] = []
        self.withdrawn = 0

    def answer(self, service: str, request: Any) -> Any:
        if service == "change_state":
            from lifecycle_msgs.msg import Transition

            self.changes.append(request.transition.id)
            ok = not (self.fail_configure and request.transition.id == Transition.TRANSITION_CONFIGURE)
            if ok:
                self.label = {Transition.TRANSITION_CONFIGURE: "inactive", Transition.TRANSITION_ACTIVATE: "active"}[
                    request.transition.id
                ]
            reply: Any = SimpleNamespace(success=ok)
        else:
            reply = SimpleNamespace(current_state=SimpleNamespace(label=self.label))
        if self.lose.get(service, 0) > 0:
            self.lose[service] -= 1
            return None
        return reply


class _Client:
    def __init__(self, node: _Node, service: str) -> None:
        self.node, self.service = node, service

    def wait_for_service(self, timeout_sec: float) -> bool:
        return True

    def call_async(self, request: Any) -> _Future:
        return _Future(self.node.answer(self.service, request))

    def remove_pending_request(self, future: _Future) -> None:
        self.node.withdrawn += 1


class _Clock:
    """time.monotonic for the manager: advanced by the stand-in's spins, never by sleeping."""

    def __init__(self) -> None:
        self.t = 1000.0

    def monotonic(self) -> float:
        return self.t


def _manager(node: _Node, clock: _Clock, timeout_s: float, monkeypatch: pytest.MonkeyPatch) -> Manager:
    def spin_until_future_complete(_n: Any, future: _Future, timeout_sec: float) -> None:
        if not future.done():
            clock.t += timeout_sec  # an answer that never comes: the whole wait passes

    def spin_once(_n: Any, timeout_sec: float) -> None:
        clock.t += timeout_sec

    rclpy = SimpleNamespace(spin_until_future_complete=spin_until_future_complete, spin_once=spin_once)
    ros_node = SimpleNamespace(
        create_client=lambda _type, name: _Client(node, name.rsplit("/", 1)[1]),
        get_namespace=lambda: "/",
    )
    m = Manager.__new__(Manager)
    m.rclpy, m.node, m.timeout_s, m.errors, m._get_clients = rclpy, ros_node, timeout_s, {}, {}
    monkeypatch.setattr(lifecycle_manager, "time", SimpleNamespace(monotonic=clock.monotonic))
    return m


def test_a_lost_get_state_answer_is_asked_again_not_waited_out(monkeypatch: pytest.MonkeyPatch) -> None:
    node, clock = _Node(lose={"get_state": 1}), _Clock()
    start = clock.t
    assert _manager(node, clock, 60.0, monkeypatch).bring("damper_controller", ["configure", "activate"]) is None
    assert node.label == "active" and len(node.changes) == 2
    # one lost answer costs one attempt, not the 60 s timeout
    assert clock.t - start == pytest.approx(ATTEMPT_S)


def test_a_lost_change_state_answer_is_settled_by_the_state_and_not_sent_twice(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    from lifecycle_msgs.msg import Transition

    node, clock = _Node(lose={"change_state": 1}), _Clock()
    assert _manager(node, clock, 60.0, monkeypatch).bring("damper_controller", ["configure", "activate"]) is None
    # the configure happened (its answer lost): the node's state said so, so it was not repeated
    assert node.changes == [Transition.TRANSITION_CONFIGURE, Transition.TRANSITION_ACTIVATE]
    assert node.label == "active" and node.withdrawn == 1


def test_a_failed_configure_whose_answer_was_lost_is_sent_again_and_reports_the_reason_once(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    from lifecycle_msgs.msg import Transition

    node, clock = _Node(lose={"change_state": 1}, fail_configure=True), _Clock()
    m = _manager(node, clock, 60.0, monkeypatch)
    reason = "key 'watchdog.stale_timeout_s': value 500.0 is out of range"
    m.errors["damper_controller"] = f"configure failed: {reason}"
    problem = m.bring("damper_controller", ["configure", "activate"])
    # still unconfigured after the lost answer: sent again, and this time the failure answered
    assert node.changes == [Transition.TRANSITION_CONFIGURE] * 2
    assert problem == f"/damper_controller: configure failed: {reason}"


def test_a_node_that_never_answers_ends_in_the_timeout(monkeypatch: pytest.MonkeyPatch) -> None:
    node, clock = _Node(lose={"get_state": 10**6, "change_state": 10**6}), _Clock()
    start = clock.t
    problem = _manager(node, clock, 5.0, monkeypatch).bring("damper_controller", ["configure"])
    assert problem == "/damper_controller: configure got no answer within 5 s"
    assert clock.t - start == pytest.approx(5.0 + ATTEMPT_S, abs=ATTEMPT_S)  # bounded by the timeout
    assert node.changes and node.label == "inactive"  # it was asked (and did it): only the answers were lost
