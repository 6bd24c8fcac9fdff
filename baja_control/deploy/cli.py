"""``baja-deploy``: install the car's systemd units, pre-warm the numba cache, rotate logs and bags.

    baja-deploy systemd --config /etc/baja/deploy.yaml --prefix ~/baja_ws/install --user baja [--dry-run]
    baja-deploy prewarm --cache-dir /var/lib/baja/numba
    baja-deploy rotate --config /etc/baja/deploy.yaml [--dry-run]
    baja-deploy check --config /etc/baja/deploy.yaml     # what real time needs, on this machine
    baja-deploy can-table config/can/damper_driver.dbc      # or --update docs/hardware.md

Thin: parsing and printing; the work is in the modules of :mod:`baja_control.deploy`.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from dataclasses import asdict
from pathlib import Path
from typing import TYPE_CHECKING

from baja_control.errors import BajaError, ConfigError

if TYPE_CHECKING:
    from baja_control.deploy.params import Deployment
    from baja_control.graph.car_graph import CarGraph

DEFAULT_UNIT_DIR = "/etc/systemd/system"


def _can_problems(deployment: Deployment, can_config: str) -> list[str]:
    """The socketcan channels of the nodes' CAN parameter file missing from deploy.yaml."""
    from baja_control.deploy.can_buses import uncovered_channels
    from baja_control.params.paths import resolve_config
    from baja_control.safe_yaml import load_file

    path = resolve_config(can_config or "can.yaml", "--can-config")
    return uncovered_channels(load_file(path, "CAN parameters"), deployment.can_interfaces, str(path))


def _car_graph(path: str) -> CarGraph:
    """The car graph of ``--car-graph`` (default: the installed config/car/car_graph.yaml)."""
    from baja_control.graph.car_graph import load_car_graph

    return load_car_graph(path or None)


def _systemd(args: argparse.Namespace) -> int:
    from baja_control.deploy import owned
    from baja_control.deploy.params import load_deployment
    from baja_control.deploy.realtime import check_graph_limits
    from baja_control.deploy.units import Install, check_install, render_units

    config = Path(args.config).absolute()
    deployment = load_deployment(config)
    check_graph_limits(_car_graph(args.car_graph), deployment.settings, str(config))
    install = Install(
        prefix=Path(args.prefix).expanduser().absolute(), user=args.user, group=args.group or args.user, config=config
    )
    check_install(install)
    problems = _can_problems(deployment, args.can_config)
    if problems:
        raise ConfigError(problems[0])
    units = render_units(deployment, install)
    unit_dir = Path(args.unit_dir)
    plans = [(owned.plan(unit_dir / name, body, args.force), body) for name, body in units.items()]
    for planned, body in plans:
        if args.dry_run:
            print(f"# {planned.path}: would {planned.action}")
            print(owned.marked(body))
        else:
            owned.write(planned, body)
            print(f"{planned.path}: {planned.action}")
    if not args.dry_run:
        print(
            "next: sudo systemctl daemon-reload && sudo systemctl enable --now baja-vehicle.service baja-rotate.timer"
        )
    return 0


def _check(args: argparse.Namespace) -> int:
    from baja_control.deploy.check import exit_code, gather
    from baja_control.deploy.params import load_deployment

    deployment = load_deployment(Path(args.config))
    graph = _car_graph(args.car_graph)
    findings = gather(deployment.settings, graph, deployment.can_interfaces, _can_problems(deployment, args.can_config))
    for finding in findings:
        print(finding.line())
    return exit_code(findings)


def _prewarm(args: argparse.Namespace) -> int:
    cache = Path(args.cache_dir or os.environ.get("NUMBA_CACHE_DIR", "")).expanduser()
    if not str(cache) or str(cache) == ".":
        raise ConfigError("--cache-dir: not given and NUMBA_CACHE_DIR is unset; expected the service's cache directory")
    cache = cache.absolute()
    if "numba" in sys.modules:
        from numba.core import config as numba_config

        loaded = str(getattr(numba_config, "CACHE_DIR", "") or "")
        if Path(loaded).absolute() != cache:
            raise ConfigError(f"--cache-dir: numba is already loaded with cache '{loaded}'; expected a fresh process")
    os.environ["NUMBA_CACHE_DIR"] = str(cache)
    cache.mkdir(parents=True, exist_ok=True)
    if not os.access(cache, os.W_OK):
        raise ConfigError(f"--cache-dir: '{cache}' is not writable by this user; expected the service user's cache")
    from baja_control.deploy.prewarm import prewarm

    reports = prewarm(cache, Path(args.config_dir) if args.config_dir else None)
    used = [r for r in reports if r.signatures]
    uncached = [r.name for r in used if r.cache_files == 0]
    if args.json:
        print(json.dumps({"cache_dir": str(cache), "kernels": [asdict(r) for r in reports]}, indent=1))
    else:
        print(
            f"numba cache {cache}: {len(used)} kernels used by the control stack, "
            f"{sum(r.cache_misses for r in used)} compiled now, {sum(r.cache_hits for r in used)} loaded"
        )
        for r in reports:
            state = (
                f"{r.signatures} signature(s), {r.cache_hits} loaded, {r.cache_misses} compiled"
                if r.signatures
                else "not used by this configuration"
            )
            print(f"  {r.name}: {state}")
    if uncached:
        print(f"error: no cache file written for {uncached} in '{cache}'", file=sys.stderr)
        return 1
    return 0


def _rotate(args: argparse.Namespace) -> int:
    from baja_control.deploy.params import load_deploy_params
    from baja_control.deploy.rotate import rotate

    params = load_deploy_params(args.config)
    out = rotate(params, dry_run=args.dry_run)
    verb = "would remove" if args.dry_run else "removed"
    if args.json:
        print(json.dumps(asdict(out), indent=1))
        return 1 if out.errors else 0
    for path in out.removed:
        print(f"{verb} {path}")
    for line in out.kept_active:
        print(f"kept (being written) {line}")
    for line in out.kept_foreign:
        print(f"kept (not the recorder's or the stack's) {line}")
    for line in out.errors:
        print(f"error: {line}", file=sys.stderr)
    print(
        f"bags: {out.bag_count}, {out.bag_bytes} B (budget {params.bag_budget_count}, "
        f"{params.bag_budget_bytes} B); ROS logs: {out.log_bytes} B (budget {params.log_budget_bytes} B)"
    )
    return 1 if out.errors else 0


def _can_table(args: argparse.Namespace) -> int:
    from baja_control.atomic import write_text_atomic
    from baja_control.deploy.wiring import blocks, dbc_table, update_document

    if args.update:
        doc = Path(args.update)
        try:
            text = doc.read_text(encoding="utf-8")
        except OSError as exc:
            raise ConfigError(f"--update: cannot read '{doc}': {exc.strerror or exc}") from None
        if not blocks(text):
            raise ConfigError(f"--update: '{doc}' has no <!-- dbc-table PATH --> block; expected at least one")
        root = Path(args.root) if args.root else doc.resolve().parents[1]
        new = update_document(text, root)
        if new != text:
            write_text_atomic(doc, new, force=True, option="--update")
        print(f"{doc}: {'updated' if new != text else 'unchanged'} ({len(blocks(text))} tables)")
        return 0
    if not args.dbc:
        raise ConfigError("can-table: expected a DBC file or --update DOC")
    print(dbc_table(Path(args.dbc)), end="")
    return 0


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="baja-deploy", description=__doc__.split("\n\n")[0])
    sub = ap.add_subparsers(dest="command", required=True)
    s = sub.add_parser("systemd", help="render and install the systemd units (baja-vehicle.service, baja-rotate.*)")
    s.add_argument("--config", required=True, help="deploy settings (a copy of config/systemd/deploy.yaml)")
    s.add_argument("--prefix", required=True, help="the colcon install directory (holds setup.bash)")
    s.add_argument("--user", required=True, help="the user the stack runs as")
    s.add_argument("--group", default="", help="its group (default: the user's name)")
    s.add_argument("--unit-dir", default=DEFAULT_UNIT_DIR, help=f"where units go (default {DEFAULT_UNIT_DIR})")
    s.add_argument("--dry-run", action="store_true", help="print the units, write nothing")
    s.add_argument("--force", action="store_true", help="replace unit files baja-deploy did not write")
    s.add_argument("--can-config", default="", help="the nodes' CAN parameters (default: the installed can.yaml)")
    s.add_argument("--car-graph", default="", help="the car-side processes (default: the installed car/car_graph.yaml)")
    s.set_defaults(func=_systemd)
    k = sub.add_parser("check", help="what real time needs on this machine: one OK/WARN/FAIL line per finding")
    k.add_argument("--config", required=True, help="deploy settings")
    k.add_argument("--can-config", default="", help="the nodes' CAN parameters (default: the installed can.yaml)")
    k.add_argument("--car-graph", default="", help="the car-side processes (default: the installed car/car_graph.yaml)")
    k.set_defaults(func=_check)
    p = sub.add_parser("prewarm", help="compile the control stack's numba kernels into the cache")
    p.add_argument("--cache-dir", default="", help="numba cache directory (default: $NUMBA_CACHE_DIR)")
    p.add_argument("--config-dir", default="", help="parameter files (default: the installed config)")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=_prewarm)
    r = sub.add_parser("rotate", help="keep ROS logs and recorder bags within the budgets of deploy.yaml")
    r.add_argument("--config", required=True, help="deploy settings")
    r.add_argument("--dry-run", action="store_true", help="print what would be removed, remove nothing")
    r.add_argument("--json", action="store_true")
    r.set_defaults(func=_rotate)
    c = sub.add_parser("can-table", help="the wiring table (frames, signals, scaling, periods) of a DBC file")
    c.add_argument("dbc", nargs="?", default="", help="DBC file to print as a Markdown table")
    c.add_argument(
        "--update",
        default="",
        metavar="DOC",
        help="rewrite every <!-- dbc-table PATH --> block of DOC from its DBC instead",
    )
    c.add_argument(
        "--root",
        default="",
        help="directory the blocks' DBC paths are relative to "
        "(default: the document's parent's parent, the repository)",
    )
    c.set_defaults(func=_can_table)
    return ap


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        code: int = args.func(args)
        return code
    except BajaError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:  # e.g. no write permission on the unit directory
        print(f"error: {exc.filename or ''}: {exc.strerror or exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
