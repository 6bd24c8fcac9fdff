"""Which parameter class each node (section of a parameter file) is read into.

Values are "module:Class" strings so importing the registry stays cheap; the
node adapters and ``baja config check`` resolve them on demand.
"""

from __future__ import annotations

import difflib
import importlib
from typing import Any

from baja_control.errors import ConfigError, brief
from baja_control.params.schema import Params

#: Every node of the graph, car side and desk side: the names a parameter file's sections may
#: use (checked here, on the car too); the desk-side classes are resolved only by
#: ``baja config check`` on a desk install.
NODE_PARAMS: dict[str, str] = {
    "vehicle_simulator": "baja_sim.desk_graph.node_params:VehicleSimulatorParams",
    "sensor_emulator": "baja_sim.desk_graph.node_params:SensorEmulatorParams",
    "system_controller": "baja_control.graph.node_params:SystemControllerNodeParams",
    "damper_controller": "baja_control.graph.node_params:DamperControllerNodeParams",
    "recorder": "baja_control.graph.node_params:RecorderParams",
    "damper_driver": "baja_control.drivers.params:DamperDriverNodeParams",
    "live_view": "baja_control.live.params:LiveViewParams",
    "daq_bridge": "baja_control.drivers.daq_params:DaqBridgeNodeParams",
}


def params_class(node: str) -> type[Params]:
    """The parameter class of ``node``; ConfigError for an unknown node."""
    try:
        target = NODE_PARAMS[node]
    except KeyError:
        raise ConfigError(f"node '{node}' has no parameter class; expected one of {sorted(NODE_PARAMS)}") from None
    module, _, name = target.partition(":")
    cls: type[Params] = getattr(importlib.import_module(module), name)
    return cls


def unknown_sections(document: Any) -> list[str]:
    """Top-level sections of a parameter file that name no known node (``/**`` apart)."""
    if not isinstance(document, dict):
        return []
    return sorted(str(k) for k in document if str(k) != "/**" and str(k).rsplit("/", 1)[-1] not in NODE_PARAMS)


def check_sections(document: Any, origin: str) -> list[str]:
    """The known nodes a parameter file configures; ConfigError for an empty file or a
    section that names no known node (a misspelled ``/damper_controler`` would otherwise
    leave that node on its defaults). ``/**`` sections apply to every node and are checked
    with each node's section."""
    if document is None or document == {}:
        raise ConfigError(
            f"{origin}: the file is empty; expected sections '/<node>: {{ros__parameters: ...}}' "
            f"for nodes {sorted(NODE_PARAMS)}"
        )
    if not isinstance(document, dict):
        raise ConfigError(
            f"{origin}: top level is {type(document).__name__}; expected a mapping of "
            "'/<node>: {ros__parameters: ...}'"
        )
    nodes = []
    for key in document:
        if not isinstance(key, str):
            raise ConfigError(f"{origin}: section {brief(key)} is not a node name; expected '/<node>'")
        if key == "/**":
            continue
        node = key.rsplit("/", 1)[-1]
        if node not in NODE_PARAMS:
            near = difflib.get_close_matches(node, list(NODE_PARAMS), n=1)
            hint = f" (did you mean '/{near[0]}'?)" if near else ""
            raise ConfigError(
                f"{origin}: section {brief(key)} names no known node{hint}; "
                f"expected one of {['/' + n for n in sorted(NODE_PARAMS)]} or '/**'"
            )
        nodes.append(node)
    if not nodes:
        raise ConfigError(
            f"{origin}: only '/**' sections; expected at least one node section of "
            f"{['/' + n for n in sorted(NODE_PARAMS)]}"
        )
    return sorted(set(nodes))


def params_file_warnings(paths: list[str], node: str, namespace: str = "") -> list[str]:
    """What a node started with ``--params-file`` ``paths`` should warn about: sections that
    name no known node (a misspelling), and no file with a section for ``node`` (it would run
    on its defaults). A shared file without this node's section is normal and not reported.
    Files that cannot be read are skipped (rcl reports them)."""
    from baja_control.params.loader import foreign_sections, read_yaml

    out: list[str] = []
    foreign: list[str] = []
    named = False
    for path in paths:
        try:
            document = read_yaml(path)
        except ConfigError:
            continue
        sections = foreign_sections(document, node, namespace)
        named = named or sections is None
        if sections is not None:
            foreign.append(f"'{path}' has {brief(sections)}")
        unknown = unknown_sections(document)
        if unknown:
            out.append(f"parameter file '{path}': sections {brief(unknown)} name no known node; they are ignored")
    if foreign and not named:
        out.append(
            f"no parameter file has a section for this node ('/{node}'): {'; '.join(foreign)}; "
            "the node runs on its defaults"
        )
    return out
