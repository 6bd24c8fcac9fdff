"""``baja config``: validate parameter files and list parameters with units and sources."""

from __future__ import annotations

import argparse
from typing import Any

from baja_sim.cli.output import add_json_flag, emit
from baja_sim.cli.parser import deprecated_aliases
from baja_sim.cli.vehicle_options import add_vehicle_option


def register(sub: Any) -> None:
    parser = sub.add_parser("config", help="validate parameter files, list parameters")
    cmds = parser.add_subparsers(dest="config_command", metavar="ACTION", required=True)

    check = cmds.add_parser("check", help="validate every known node section of parameter files")
    check.add_argument("files", nargs="+", help="ROS 2 parameter files (config/*.yaml)")
    add_json_flag(check)
    check.set_defaults(func=run_check)

    show = cmds.add_parser("show", help="list a node's parameters: value, unit, range, source")
    show.add_argument("node", help="node name, e.g. vehicle_simulator")
    show.add_argument(
        "--params-file",
        action="append",
        default=[],
        metavar="FILE",
        help="parameter file to read the node's values from (repeatable, later files win; default: the "
        "declared defaults)",
    )
    add_vehicle_option(
        show,
        help="vehicle_simulator: the car of vehicle.yaml of the configuration directory with this file laid "
        "over it (repeatable, later files win), as the run commands read it",
    )
    add_json_flag(show)
    deprecated_aliases(show, {"--file": "--params-file"})
    show.set_defaults(func=run_show)

    init = cmds.add_parser("init", help="copy the car's parameter files into DIR to edit for your own car")
    init.add_argument("directory", metavar="DIR", help="a new or empty directory")
    add_json_flag(init)
    init.set_defaults(func=run_init)


def run_init(args: argparse.Namespace) -> int:
    from baja_sim.config_scaffold import init_config

    made = init_config(args.directory)
    if args.json:
        emit({"directory": str(made.directory), "files": list(made.files), "source": str(made.source)}, True)
        return 0
    print(f"wrote {len(made.files)} files to {made.directory} (copied from {made.source}):")
    for name in made.files:
        print(f"  {name}")
    print("point baja at them (add it to your shell profile to keep it):")
    print(f"  {made.export_line}")
    return 0


def run_check(args: argparse.Namespace) -> int:
    from baja_control.params import load_params, read_yaml
    from baja_control.params.registry import check_sections, params_class

    results = []
    for path in args.files:
        for node in check_sections(read_yaml(path), path):
            load_params(path, params_class(node), node)
            results.append({"file": path, "node": node, "valid": True})
    emit({"checked": results}, args.json)
    return 0


def run_show(args: argparse.Namespace) -> int:
    from baja_control.errors import ConfigError
    from baja_control.params import load_params_files
    from baja_control.params.registry import params_class

    cls = params_class(args.node)
    files = list(args.params_file)
    if args.vehicle:
        from baja_sim.api import VEHICLE_NODE
        from baja_sim.cli.vehicle_options import vehicle_paths

        if args.node != VEHICLE_NODE:
            raise ConfigError(f"--vehicle: a vehicle file; {args.node!r} is not read from one (use --params-file)")
        files = [*vehicle_paths(args), *files]
    if len(files) == 1:  # the file's own one-line errors
        from baja_control.params import load_params

        values = load_params(files[0], cls, args.node)
    else:
        values = load_params_files(files, cls, args.node) if files else cls()
    flat = _flatten(values.to_mapping())
    rows = [
        {
            "name": leaf.name,
            "value": flat[leaf.name],
            "unit": leaf.spec.unit,
            "range": [leaf.spec.lo, leaf.spec.hi],
            "choices": list(leaf.spec.choices) if leaf.spec.choices is not None else None,
            "source": leaf.spec.source,
        }
        for leaf in cls.leaves()
    ]
    if args.json:
        emit(rows, True)
        return 0
    table = [("name", "value", "unit", "range", "source")]
    table += [(r["name"], value_text(r["value"]), r["unit"], range_text(r), r["source"]) for r in rows]
    widths = [max(len(row[i]) for row in table) for i in range(4)]
    for row in table:
        print("  ".join(cell.ljust(w) for cell, w in zip(row[:4], widths, strict=True)) + "  " + row[4])
    return 0


def value_text(value: Any) -> str:
    """A parameter's value exactly as it loads (no rounding: it is a setting, not a result),
    a list as its items: ``-1.0, -0.5, 0.0``."""
    if isinstance(value, (list, tuple)):
        return ", ".join(str(v) for v in value) if value else "(none)"
    return str(value)


def range_text(row: dict[str, Any]) -> str:
    """What a parameter accepts, as a person reads it: ``0 .. 2``, ``>= 0``, ``soft | handling``, ``any``."""
    if row["choices"]:
        return " | ".join(str(c) for c in row["choices"])
    lo, hi = row["range"]
    if lo is not None and hi is not None:
        return f"{lo:g} .. {hi:g}"
    if lo is not None:
        return f">= {lo:g}"
    if hi is not None:
        return f"<= {hi:g}"
    return "any"


def _flatten(mapping: dict[str, Any], prefix: str = "") -> dict[str, Any]:
    out: dict[str, Any] = {}
    for key, value in mapping.items():
        if isinstance(value, dict):
            out.update(_flatten(value, f"{prefix}{key}."))
        else:
            out[prefix + key] = value
    return out
