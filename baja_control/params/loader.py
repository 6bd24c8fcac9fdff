"""Read ROS 2 parameter files (``/<node>: ros__parameters: ...``) into Params.

One loader serves the offline code and the nodes' ``--params-file``: the same
file, the same validation. A file may hold sections for several nodes; only
the section of the node asked for (and the ``/**`` wildcard section) is read,
and every key in them must be known to the parameter class.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any, TypeVar

import yaml

from baja_control.errors import ConfigError, brief
from baja_control.params.schema import Params
from baja_control.safe_yaml import load_file

P = TypeVar("P", bound=Params)

#: Parameters that rclpy itself understands; accepted and ignored here.
ROS_BUILTIN_KEYS = frozenset({"use_sim_time", "start_type_description_service", "qos_overrides"})


def read_yaml(path: str | Path) -> Any:
    """Parse a parameter file (bounded: :mod:`baja_control.safe_yaml`); errors name the file and line."""
    return load_file(path, what="parameter file", origin=str(path))


def node_section(document: Any, node: str, origin: str, namespace: str = "") -> dict[str, Any]:
    """The merged ``ros__parameters`` of ``/**`` and ``node`` in a parsed file.

    ``node`` is the node name without slash; the keys ``node``, ``/node``,
    ``/**/node`` (any namespace, as rcl reads it) and ``/<namespace>/node`` match it. Raises if
    the file has no section for it.
    """
    if not isinstance(document, Mapping):
        raise ConfigError(
            f"{origin}: top level is {type(document).__name__}; expected a mapping of "
            "'/<node_name>: {{ros__parameters: ...}}'"
        )
    ns = namespace.strip("/")
    names = {node, f"/{node}", f"/**/{node}"} | ({f"/{ns}/{node}", f"{ns}/{node}"} if ns else set())
    merged: dict[str, Any] = {}
    found = False
    for key in ("/**", *sorted(k for k in document if k in names)):
        if key not in document:
            continue
        section = document[key]
        if not isinstance(section, Mapping) or "ros__parameters" not in section:
            raise ConfigError(f"{origin}: section '{key}' has no 'ros__parameters' mapping")
        extra = sorted(map(str, set(section) - {"ros__parameters"}))
        if extra:
            raise ConfigError(
                f"{origin}: section '{key}': unknown key {brief(extra[0])}; expected only 'ros__parameters'"
            )
        body = section["ros__parameters"] or {}
        if not isinstance(body, Mapping):
            raise ConfigError(f"{origin}: section '{key}': 'ros__parameters' is {brief(body)}; expected a mapping")
        _deep_merge(merged, body)
        found = found or key != "/**"
    if not found:
        raise ConfigError(
            f"{origin}: no section for node '{node}'; expected a top-level key '/{node}' "
            f"(found {brief(sorted(map(str, document)))})"
        )
    # non-string keys are kept: from_mapping reports them with the origin
    return {k: v for k, v in merged.items() if not (isinstance(k, str) and k.split(".")[0] in ROS_BUILTIN_KEYS)}


def foreign_sections(document: Any, node: str, namespace: str = "") -> list[str] | None:
    """The sections of a parameter file when none of them is read by ``node``, else None.

    A node given such a file runs on its defaults for everything the file meant to set
    (a misspelled ``/damper_controler``); the node warns with this list. ``/**`` counts
    as naming every node.
    """
    if not isinstance(document, Mapping) or not document:
        return None
    ns = namespace.strip("/")
    names = {"/**", node, f"/{node}", f"/**/{node}"} | ({f"/{ns}/{node}", f"{ns}/{node}"} if ns else set())
    keys = [str(k) for k in document]
    return None if any(k in names for k in keys) else sorted(keys)


def params_files_in_args(argv: list[str]) -> list[str]:
    """The ``--params-file`` paths inside the ``--ros-args`` sections of a command line
    (a section ends at ``--`` or at the next ``--ros-args``)."""
    files: list[str] = []
    inside = False
    i = 0
    while i < len(argv):
        arg = argv[i]
        if arg == "--ros-args":
            inside = True
        elif arg == "--":
            inside = False
        elif inside and arg == "--params-file" and i + 1 < len(argv):
            files.append(argv[i + 1])
            i += 1
        i += 1
    return files


def _deep_merge(into: dict[str, Any], new: Mapping[str, Any]) -> None:
    for key, value in new.items():
        if isinstance(value, Mapping) and isinstance(into.get(key), dict):
            _deep_merge(into[key], value)
        elif isinstance(value, Mapping):
            into[key] = {}
            _deep_merge(into[key], value)
        else:
            into[key] = value


def load_params(path: str | Path, cls: type[P], node: str, namespace: str = "") -> P:
    """Build a validated ``cls`` from the section of ``node`` in ``path``."""
    origin = str(path)
    section = node_section(read_yaml(path), node, origin, namespace)
    return cls.from_mapping(section, origin=f"{origin}: /{node}")


def dump_params(params: Params, node: str) -> str:
    """YAML text of ``params`` in the ROS parameter-file layout (round-trips)."""
    # '/**/node' so the node reads it under any namespace (rcl's wildcard), as config/ does
    return yaml.safe_dump({f"/**/{node}": {"ros__parameters": params.to_mapping()}}, sort_keys=False)


def load_params_files(paths: Sequence[str | Path], cls: type[P], node: str, namespace: str = "") -> P:
    """Like ROS with several ``--params-file``: later files override earlier ones.

    Files without a section for ``node`` are skipped; at least one must have one.
    """
    merged: dict[str, Any] = {}
    found = False
    for path in paths:
        document = read_yaml(path) or {}
        try:
            section = node_section(document, node, str(path), namespace)
        except ConfigError as exc:
            if "no section for node" in str(exc):
                continue
            raise
        found = True
        _deep_merge(merged, section)
    if not found:
        raise ConfigError(f"{[str(p) for p in paths]}: no section for node '{node}' in any file")
    return cls.from_mapping(merged, origin=f"{', '.join(map(str, paths))}: /{node}")
