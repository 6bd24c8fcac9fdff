"""Managed (lifecycle) nodes with validated parameters: the car's command path.

A :class:`ManagedParamsNode` is an ``rclpy.lifecycle`` node (services ``~/change_state``,
``~/get_state``, ...; events on ``~/transition_event``) whose parameters are one validated
``Params`` object. It starts *unconfigured* and commands nothing; the transitions do the
work, each in one hook of the subclass:

- configure: read and validate the parameters (a bad one: FAILURE, one log line naming it;
  the node stays unconfigured and can be configured again once fixed), then
  ``_configure()`` builds the core (inverse, bus, publishers); -> inactive.
- activate: ``_activate()`` starts commanding; -> active.
- deactivate: ``_deactivate()`` commands the configured fail-safe; -> inactive.
- cleanup: ``_cleanup()`` releases what configure built; -> unconfigured.
- shutdown (from any state): the fail-safe if configured, then the release; -> finalized.
- error (an exception in a transition): the fail-safe if possible, the release; ->
  unconfigured.

Parameters at run time: the ones configure reads (every one but TUNABLE's, and
``use_sim_time``: the clock the watchdog and the freshness rules are built on) are taken
only while unconfigured, and the next configure applies them; while inactive or active a
set is refused with the way to do it (deactivate, cleanup, set, configure, activate). The
TUNABLE ones are taken while unconfigured or inactive (``_tuned`` applies them; activate
then commands with them) and refused while active (deactivate, set, activate).

The transitions are driven from outside: ``baja_control.nodes.lifecycle_manager`` (the
launch files and ``baja graph run`` run it), ``ros2 lifecycle set``, or any client of
``~/change_state``. The lean executor serves the lifecycle services like the parameter
services (one more handle each in its wait set, no timer, no wake-up of their own).
"""

from __future__ import annotations

from typing import Any, TypeVar

from rclpy.lifecycle import LifecycleNodeMixin, LifecycleState, TransitionCallbackReturn
from rclpy.subscription import Subscription
from rclpy.timer import Timer

from baja_control.errors import BajaError
from baja_control.nodes.params_bridge import ParamsNode
from baja_control.params import Params

P = TypeVar("P", bound=Params)

UNCONFIGURED, INACTIVE, ACTIVE, FINALIZED = "unconfigured", "inactive", "active", "finalized"


class ManagedParamsNode(LifecycleNodeMixin, ParamsNode[P]):
    """A lifecycle node whose parameters are validated at configure (see the module doc)."""

    READ_ONLY_AT_RUN_TIME = False  # taken while unconfigured, applied by the next configure

    def __init__(self, node_name: str, params_cls: type[P], **kwargs: Any) -> None:
        ParamsNode.__init__(self, node_name, params_cls, defer_errors=True, **kwargs)
        LifecycleNodeMixin.__init__(self)
        #: The lifecycle state as the hot path reads it (a plain attribute, no rcl call).
        self.lifecycle_state = UNCONFIGURED
        self.configured = False
        if self.params_error is not None:
            self.get_logger().error(f"parameters invalid: {self.params_error}; configure fails until fixed")

    # -- runtime parameters ----------------------------------------------------------------
    def _sim_time_refusal(self, value: Any) -> str | None:
        if value == self.get_parameter("use_sim_time").value or self.lifecycle_state == UNCONFIGURED:
            return None
        return (
            f"'use_sim_time' of {self.get_name()} takes effect at configure only (its watchdog and "
            f"freshness rules are built on the clock); refused while {self.lifecycle_state}: deactivate, "
            "cleanup, set, configure and activate (or restart the node)"
        )

    def _update_refusal(self, names: list[str]) -> str | None:
        state = self.lifecycle_state
        fixed = [n for n in names if not self.is_tunable(n)]
        if fixed and state != UNCONFIGURED:
            return (
                f"valid, but {fixed[0]!r} of {self.get_name()} takes effect at configure only; refused while "
                f"{state}: deactivate, cleanup, set, configure and activate (or restart the node)"
            )
        if state == ACTIVE:
            return (
                f"valid, but {self.get_name()} is active: deactivate (fail-safe), set, activate to change {names[0]!r}"
            )
        return None

    # -- hooks of the subclass -------------------------------------------------------------
    def _configure(self) -> None:
        """Build the core from ``self.params``; raise BajaError naming the bad value."""

    def _activate(self) -> None:
        """Start commanding."""

    def _deactivate(self, reason: str) -> None:
        """Command the configured fail-safe (``reason`` for the log and the diagnostics)."""

    def _cleanup(self) -> None:
        """Release everything ``_configure`` built (it may have stopped half-way)."""

    # -- the transitions -------------------------------------------------------------------
    def on_configure(self, state: LifecycleState) -> TransitionCallbackReturn:
        try:
            self.load_params()
            self._configure()
        except BajaError as exc:
            self.get_logger().error(f"configure failed: {exc}")
            self._release()
            return TransitionCallbackReturn.FAILURE
        except Exception as exc:
            self.get_logger().error(f"configure failed: {type(exc).__name__}: {exc}")
            return TransitionCallbackReturn.ERROR
        self.configured = True
        self.lifecycle_state = INACTIVE
        self.get_logger().info("configured (inactive: fail-safe commanded until activated)")
        return TransitionCallbackReturn.SUCCESS

    def on_activate(self, state: LifecycleState) -> TransitionCallbackReturn:
        self._activate()
        self.lifecycle_state = ACTIVE
        self.get_logger().info("active: commanding")
        return super().on_activate(state)

    def on_deactivate(self, state: LifecycleState) -> TransitionCallbackReturn:
        self.lifecycle_state = INACTIVE
        self._deactivate("deactivated")
        self.get_logger().info("inactive: fail-safe commanded")
        return super().on_deactivate(state)

    def on_cleanup(self, state: LifecycleState) -> TransitionCallbackReturn:
        self._release()
        self.get_logger().info("cleaned up (unconfigured)")
        return TransitionCallbackReturn.SUCCESS

    def on_shutdown(self, state: LifecycleState) -> TransitionCallbackReturn:
        if self.configured:
            self.lifecycle_state = INACTIVE
            self._deactivate("shutting down")
        self._release()
        self.lifecycle_state = FINALIZED
        self.get_logger().info("shut down (finalized)")
        return TransitionCallbackReturn.SUCCESS

    def on_error(self, state: LifecycleState) -> TransitionCallbackReturn:
        try:
            if self.configured:
                self.lifecycle_state = INACTIVE
                self._deactivate("error")
        finally:
            self._release()
        self.get_logger().error("error: fail-safe commanded, released (unconfigured)")
        return TransitionCallbackReturn.SUCCESS

    def _destroy_entities(self, entities: list[Any]) -> None:
        """Destroy what ``_configure`` created (timers, subscriptions, publishers), newest first."""
        for entity in reversed(entities):
            if isinstance(entity, Timer):
                self.destroy_timer(entity)
            elif isinstance(entity, Subscription):
                self.destroy_subscription(entity)
            else:
                self.destroy_publisher(entity)

    def _release(self) -> None:
        self._cleanup()
        self.configured = False
        self.lifecycle_state = UNCONFIGURED
