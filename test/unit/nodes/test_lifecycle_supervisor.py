"""The lifecycle supervisor's decisions (``lifecycle_manager --supervise``), on a stand-in for
the ROS side: a node found unconfigured (respawned, or back from its error state) is brought
up again and counted; one that does not answer is waited for; a finalized node, or one that
cannot be brought up again, ends the supervisor; an inactive node (deliberately deactivated)
is left alone."""

from __future__ import annotations

import pytest

pytest.importorskip("diagnostic_msgs")

from baja_control.nodes.lifecycle_manager import Supervisor, parse


class _Publisher:
    def __init__(self) -> None:
        self.sent: list = []

    def publish(self, msg) -> None:
        self.sent.append(msg)


class _Clock:
    def now(self):
        from rclpy.time import Time

        return Time(nanoseconds=1)


class _Node:
    def __init__(self) -> None:
        self.pub = _Publisher()

    def create_publisher(self, *args, **kwargs):
        return self.pub

    def get_clock(self):
        return _Clock()


class FakeManager:
    """States to report per poll, and a record of the bring-ups asked for."""

    def __init__(self, states: dict[str, list], bring_result: str | None = None) -> None:
        self.node = _Node()
        self.states = states
        self.brought: list[str] = []
        self.bring_result = bring_result

    def fqn(self, name: str) -> str:
        return f"/{name}"

    def state(self, name: str, timeout_s: float):
        return self.states[name].pop(0)

    def bring(self, name: str, transitions: list[str]):
        self.brought.append(name)
        return self.bring_result


def test_a_respawned_node_is_brought_up_again_and_counted(capsys) -> None:
    m = FakeManager({"damper_driver": [None, "unconfigured", "active"], "damper_controller": ["active"] * 3})
    s = Supervisor(m, ["damper_controller", "damper_driver"], ["configure", "activate"], 0.25)
    assert s.poll() is None  # the driver's process is down: waited for
    assert "not answering" in capsys.readouterr().out
    assert s.poll() is None and m.brought == ["damper_driver"] and s.reactivations["damper_driver"] == 1
    assert "/damper_driver re-activated" in capsys.readouterr().out
    assert s.poll() is None and m.brought == ["damper_driver"]  # active again: nothing to do
    diag = m.node.pub.sent[-1]
    counts = {st.name: st.values[0].value for st in diag.status}
    assert counts["lifecycle_supervisor: /damper_driver"] == "1"


def test_an_inactive_node_is_left_alone() -> None:
    m = FakeManager({"damper_controller": ["inactive", "inactive"]})
    s = Supervisor(m, ["damper_controller"], ["configure", "activate"], 0.25)
    assert s.poll() is None and s.poll() is None and m.brought == []


def test_a_finalized_node_or_a_failed_bring_up_ends_the_supervisor() -> None:
    m = FakeManager({"damper_driver": ["finalized"]})
    problem = Supervisor(m, ["damper_driver"], ["configure", "activate"], 0.25).poll()
    assert problem is not None and "finalized" in problem
    m = FakeManager({"damper_driver": ["unconfigured"]}, bring_result="/damper_driver: configure failed: bad dbc")
    assert Supervisor(m, ["damper_driver"], ["configure", "activate"], 0.25).poll() == (
        "/damper_driver: configure failed: bad dbc"
    )


def test_the_supervisor_options_are_checked() -> None:
    args = parse(["damper_driver", "--supervise", "--poll-period", "0.5"])
    assert args.supervise and args.poll_period == 0.5
    with pytest.raises(SystemExit):
        parse(["damper_driver", "--supervise", "--poll-period", "0"])
