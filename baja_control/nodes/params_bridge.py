"""ROS 2 parameters <-> typed Params objects, with one validation path.

A node built on :class:`ParamsNode` accepts its ``--params-file`` (and ``-p``
overrides), checks them with the same rules as the offline loader (strict
types, ranges, unknown keys rejected), declares every leaf with a descriptor
(unit, range and source in the description) and rejects invalid runtime
updates with the reason. A bad file ends the node with an error naming the key.

Runtime updates: a valid value is taken only where it takes effect. A plain node builds its
cores at start-up, so its parameters are declared read-only, except the ones it lists in
``TUNABLE`` (dotted prefixes, e.g. the system controller's law gains), which it takes when
``_tuning_refusal()`` has no objection (validated with the file's checks, logged, handed to
``_tuned``). ``use_sim_time`` (the node's clock, which its timers and freshness rules were
built on) is refused once the node runs. A managed node (:mod:`baja_control.nodes.managed`)
refines both rules by its lifecycle state.
"""

from __future__ import annotations

import gc
import signal
import sys
import time
import typing
from collections.abc import Callable
from typing import Any, Generic, TypeVar

import rclpy
from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor, ParameterType, SetParametersResult
from rclpy.node import Node
from rclpy.parameter import Parameter

from baja_control.errors import BajaError, ConfigError
from baja_control.params import LeafInfo, Params
from baja_control.params.loader import ROS_BUILTIN_KEYS, params_files_in_args

P = TypeVar("P", bound=Params)


def descriptor_for(leaf: LeafInfo) -> ParameterDescriptor:
    """ROS descriptor carrying the leaf's unit, range and source."""
    spec = leaf.spec
    text = f"[{spec.unit or '-'}] {spec.description} (source: {spec.source})".replace("  ", " ")
    desc = ParameterDescriptor(name=leaf.name, description=text, type=_ros_type(leaf.type), dynamic_typing=False)
    if spec.lo is not None and spec.hi is not None and leaf.type in (float, int):
        if leaf.type is float:
            desc.floating_point_range = [
                FloatingPointRange(from_value=float(spec.lo), to_value=float(spec.hi), step=0.0)
            ]
        else:
            desc.integer_range = [IntegerRange(from_value=int(spec.lo), to_value=int(spec.hi), step=0)]
    if spec.choices is not None:
        desc.additional_constraints = f"one of {list(spec.choices)}"
    return desc


_SCALAR_TYPES: dict[Any, int] = {
    float: ParameterType.PARAMETER_DOUBLE,
    int: ParameterType.PARAMETER_INTEGER,
    bool: ParameterType.PARAMETER_BOOL,
    str: ParameterType.PARAMETER_STRING,
}
_ARRAY_TYPES: dict[Any, int] = {
    float: ParameterType.PARAMETER_DOUBLE_ARRAY,
    int: ParameterType.PARAMETER_INTEGER_ARRAY,
    bool: ParameterType.PARAMETER_BOOL_ARRAY,
    str: ParameterType.PARAMETER_STRING_ARRAY,
}


def _ros_type(tp: Any) -> int:
    if typing.get_origin(tp) is tuple:
        return _ARRAY_TYPES[typing.get_args(tp)[0]]
    return _SCALAR_TYPES[tp]


def _nest(flat: dict[str, Any]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for key, value in flat.items():
        node = out
        *heads, last = key.split(".")
        for head in heads:
            node = node.setdefault(head, {})
        node[last] = list(value) if isinstance(value, (list, tuple)) else value
    return out


class ParamsNode(Node, Generic[P]):
    """A node whose parameters are one validated ``Params`` object, ``self.params`` (runtime
    updates: see the module doc)."""

    #: Dotted prefixes of the parameters a running node takes (``_tuned`` applies them).
    TUNABLE: tuple[str, ...] = ()
    #: Whether the parameters outside TUNABLE are declared read-only (they never change once
    #: the node runs); a managed node takes them while unconfigured.
    READ_ONLY_AT_RUN_TIME = True

    def __init__(self, node_name: str, params_cls: type[P], defer_errors: bool = False, **kwargs: Any) -> None:
        super().__init__(
            node_name,
            allow_undeclared_parameters=True,
            automatically_declare_parameters_from_overrides=True,
            **kwargs,
        )
        self._params_cls = params_cls
        self._validating = False
        self._loading = False  # load_params declares and describes: not an update
        #: Why the parameters are not valid (``defer_errors``: kept for a lifecycle node's
        #: configure, which reports it); None when ``self.params`` is loaded.
        self.params_error: str | None = None
        self._warn_foreign_files()
        try:
            self.load_params()
        except ConfigError as exc:
            if not defer_errors:
                raise
            self.params_error = str(exc)

    def load_params(self) -> P:
        """Validate the node's current parameter values into ``self.params`` (ConfigError
        naming the key otherwise), declare every leaf with its descriptor, and from then on
        check every update."""
        given = {name: p.value for name, p in self._parameters.items() if name.split(".")[0] not in ROS_BUILTIN_KEYS}
        origin = f"node '{self.get_fully_qualified_name()}' parameters"
        self.params: P = self._params_cls.from_mapping(_nest(given), origin=origin)
        self._loading = True
        try:
            for leaf in self._params_cls.leaves():
                value = _ros_value(_lookup(self.params, leaf.name))
                desc = descriptor_for(leaf)
                desc.read_only = self.READ_ONLY_AT_RUN_TIME and not self.is_tunable(leaf.name)
                if not self.has_parameter(leaf.name):
                    self.declare_parameter(leaf.name, value, desc)
                elif not self.describe_parameter(leaf.name).read_only:
                    self.set_descriptor(leaf.name, desc)
        finally:
            self._loading = False
        if not self._validating:
            self.add_on_set_parameters_callback(self._validate_update)
            self._validating = True
        self.params_error = None
        return self.params

    def _warn_foreign_files(self) -> None:
        """Warn when the ``--params-file`` files would leave this node on its defaults
        without a word: none of them has a section for it, or one has a section that names
        no known node (a misspelled ``/damper_controler``). A shared file without this
        node's section is normal (control.yaml for the recorder) and is not reported."""
        from baja_control.params.registry import params_file_warnings

        for text in params_file_warnings(
            params_files_in_args(_INIT_ARGS or sys.argv), self.get_name(), self.get_namespace()
        ):
            self.get_logger().warning(text)

    # -- runtime updates -------------------------------------------------------------------
    def is_tunable(self, name: str) -> bool:
        """Whether a running node may take parameter ``name`` (one of TUNABLE's prefixes)."""
        return any(name == t or name.startswith(t + ".") for t in self.TUNABLE)

    def _sim_time_refusal(self, value: Any) -> str | None:
        """Why ``use_sim_time := value`` is refused now (None: accepted)."""
        if value == self.get_parameter("use_sim_time").value:
            return None
        return (
            f"'use_sim_time' of {self.get_name()} is fixed at start-up (its clock, timers and freshness "
            "rules were built on it); restart the node with the new value"
        )

    def _update_refusal(self, names: list[str]) -> str | None:
        """Why a valid update of ``names`` is refused now (None: it is taken)."""
        fixed = [n for n in names if not self.is_tunable(n)]
        if fixed:
            name = self.get_name()
            return f"valid, but {name} applies {fixed[0]!r} at start-up only; restart the node with the new value"
        return self._tuning_refusal()

    def _tuning_refusal(self) -> str | None:
        """Why the TUNABLE parameters cannot be taken now (None: they can)."""
        return None

    def _tuned(self, old: P, new: P, changes: str) -> None:
        """Apply an accepted update (``self.params`` is already ``new``; ``changes`` in words)."""

    def _validate_update(self, updates: list[Parameter]) -> SetParametersResult:
        if self._loading:
            return SetParametersResult(successful=True)
        for p in updates:
            if p.name == "use_sim_time":
                reason = self._sim_time_refusal(p.value)
                if reason is not None:
                    self.get_logger().warning(f"parameter update refused: {reason}")
                    return SetParametersResult(successful=False, reason=reason)
        if all(p.name.split(".")[0] in ROS_BUILTIN_KEYS for p in updates):
            return SetParametersResult(successful=True)  # rclpy's own (qos_overrides are read-only)
        mapping = self.params.to_mapping()
        flat = {leaf.name for leaf in self._params_cls.leaves()}
        for p in updates:
            if p.name.split(".")[0] in ROS_BUILTIN_KEYS:
                continue
            if p.name not in flat:
                return SetParametersResult(successful=False, reason=f"unknown parameter '{p.name}'")
            node = mapping
            *heads, last = p.name.split(".")
            for head in heads:
                node = node[head]
            node[last] = list(p.value) if isinstance(p.value, (list, tuple)) or hasattr(p.value, "tolist") else p.value
        try:
            new = self._params_cls.from_mapping(mapping, origin="parameter update")
        except ConfigError as exc:
            self.get_logger().warning(f"rejected parameter update: {exc}")
            return SetParametersResult(successful=False, reason=str(exc))
        names = [p.name for p in updates if p.name.split(".")[0] not in ROS_BUILTIN_KEYS]
        # A value that would change nothing now must not be taken silently: the operator
        # would think it applied.
        reason = self._update_refusal(names)
        if reason is not None:
            self.get_logger().info(f"parameter update refused: {reason}")
            return SetParametersResult(successful=False, reason=reason)
        old, self.params = self.params, new
        changes = ", ".join(f"{n} = {_lookup(new, n)!r} (was {_lookup(old, n)!r})" for n in names)
        self.get_logger().info(f"parameters changed: {changes}")
        self._tuned(old, new, changes)
        return SetParametersResult(successful=True)


def _lookup(params: Params, dotted: str) -> Any:
    value: Any = params
    for part in dotted.split("."):
        value = getattr(value, part)
    return value


def _ros_value(value: Any) -> Any:
    return list(value) if isinstance(value, tuple) else value


#: The command line given to rclpy.init by :func:`run_nodes` (read for the --params-file names).
_INIT_ARGS: list[str] | None = None


def _ros_error_line(exc: BaseException) -> str:
    """The first line of an rcl error, without the C source positions (', at .../x.c:123')."""
    text = (str(exc).strip().splitlines() or [type(exc).__name__])[0]
    return text.split(", at /")[0].removeprefix("failed to initialize rcl: ")


def run_node(factory: Callable[[], Node], args: list[str] | None = None) -> int:
    """Init rclpy, build the node, spin until SIGINT/SIGTERM, shut down cleanly (see run_nodes)."""
    return run_nodes([factory], args)


def run_nodes(
    factories: list[Callable[..., Node]],
    args: list[str] | None = None,
    wire: Callable[[list[Node]], None] | None = None,
) -> int:
    """Init rclpy, build the nodes (in order), spin them on one :class:`LeanExecutor` until
    SIGINT/SIGTERM or shutdown, then close them while the context is still valid.

    Signals are handled here, not by rclpy (whose handler invalidates the context at once):
    a node's ``close()`` can still publish, e.g. the damper controller's fail-safe command
    on the way out. ``wire(nodes)`` connects composed nodes after they are built. A
    configuration or data error while building a node is printed on one line (naming the
    key) and gives exit code 2; so does an rclpy error at start (e.g. bad ``--ros-args``).
    After a stop the exit code is the largest ``exit_code`` of the nodes (0 if none sets one):
    a node that stopped the executor because it failed at its job (the recorder's bag write: 1).
    """
    global _INIT_ARGS
    from rclpy._rclpy_pybind11 import RCLError, UnknownROSArgsError
    from rclpy.exceptions import NameValidationException, ParameterException
    from rclpy.signals import SignalHandlerOptions

    from baja_control.nodes import realtime
    from baja_control.nodes.executor import LeanExecutor

    _INIT_ARGS = list(args if args is not None else sys.argv)
    try:
        rclpy.init(args=_INIT_ARGS, signal_handler_options=SignalHandlerOptions.NO)
    except (RCLError, UnknownROSArgsError) as exc:
        print(f"error: invalid ROS arguments: {_ros_error_line(exc)}", file=sys.stderr)
        return 2
    nodes: list[Node] = []
    executor: LeanExecutor | None = None
    stop = {"signals": 0}

    def on_signal(signum: int, frame: object) -> None:
        # A second signal (systemd and launch both signal every node) waits for the first
        # stop to finish: the nodes' close() (the recorder's report and metadata, the
        # fail-safe frames) is never cut short; SIGKILL after the unit's stop timeout is the
        # backstop for a close that hangs.
        stop["signals"] += 1
        if executor is not None:
            executor.shutdown()
        if stop["signals"] == 2:
            print(f"{signal.Signals(signum).name} again: still closing cleanly", file=sys.stderr, flush=True)

    previous = {sig: signal.signal(sig, on_signal) for sig in (signal.SIGINT, signal.SIGTERM)}
    try:
        try:
            for factory in factories:
                nodes.append(factory())
            if wire is not None:
                wire(nodes)
        except BajaError as exc:
            print(f"error: {exc}", file=sys.stderr)
            return 2
        except UnknownROSArgsError as exc:
            print(f"error: invalid ROS arguments: unknown {exc}", file=sys.stderr)
            return 2
        except (RCLError, NameValidationException, ParameterException) as exc:
            print(f"error: invalid ROS arguments or parameters: {_ros_error_line(exc)}", file=sys.stderr)
            return 2
        # Everything built so far (numpy, scipy, numba, the cores) lives for the whole run:
        # move it out of the collector's reach so a full collection cannot pause a cycle.
        gc.collect()
        gc.freeze()
        try:  # mlockall (and the freeze again) when the car graph asks for it
            realtime.apply(name=nodes[0].get_name() if nodes else "")
        except realtime.MemoryLockError as exc:
            print(f"error: {exc}", file=sys.stderr)
            return 2
        executor = LeanExecutor(nodes[0].context)
        for node in nodes:
            executor.add_node(node)
        if stop["signals"]:
            executor.shutdown()
        waker = SignalWaker(executor)
        # A node that need not answer at once (the recorder) asks to be woken at most every
        # `wake_interval_s`: everything that arrived meanwhile is taken in one pass.
        interval = max(float(getattr(node, "wake_interval_s", 0.0)) for node in nodes)
        try:
            while not executor.stopped and executor.context.ok():
                executor.spin_once(-1.0)
                if interval > 0.0 and not executor.stopped:
                    time.sleep(interval)
        except KeyboardInterrupt:
            pass
        except Exception:
            if executor.context.ok() and not stop["signals"]:
                raise
        finally:
            waker.close()
    finally:
        try:
            for node in reversed(nodes):
                close = getattr(node, "close", None)
                if callable(close):
                    close()
            for node in reversed(nodes):
                node.destroy_node()
            if executor is not None:
                executor.destroy()
        except KeyboardInterrupt:  # a second signal during shutdown: finish anyway
            pass
        for sig, handler in previous.items():
            signal.signal(sig, handler)
        rclpy.try_shutdown()
    # A node that failed at its job (the recorder's bag write) says so with a non-zero exit_code.
    return max((int(getattr(node, "exit_code", 0)) for node in nodes), default=0)


class SignalWaker:
    """Wakes the executor's wait the moment a signal arrives.

    Python runs signal handlers in the main thread only between bytecodes, so one blocked
    in rcl's wait would not see SIGINT/SIGTERM until something else woke it. The C-level
    handler writes the signal number to a pipe (``signal.set_wakeup_fd``); this thread,
    blocked on that pipe at no cost, triggers the executor's guard condition; the wait
    returns and the Python handler runs. No polling: an idle node uses no CPU.
    """

    def __init__(self, executor: Any) -> None:
        import os
        import threading

        self._read, self._write = os.pipe()
        os.set_blocking(self._write, False)
        self._previous = signal.set_wakeup_fd(self._write)
        self._executor = executor
        self._thread = threading.Thread(target=self._run, name="signal_waker", daemon=True)
        self._thread.start()

    def _run(self) -> None:
        import os

        while True:
            try:
                data = os.read(self._read, 64)
            except OSError:
                return
            if not data:
                return
            self._executor.wake()

    def close(self) -> None:
        import os

        signal.set_wakeup_fd(self._previous)
        os.close(self._write)  # the reader sees end of file and ends
        self._thread.join(timeout=1.0)
        os.close(self._read)
