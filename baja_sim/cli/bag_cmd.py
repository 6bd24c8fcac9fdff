"""``baja bag import`` (logger CSV -> bag) and ``baja bag recover`` (bag whose writer was killed)."""

from __future__ import annotations

import argparse
import sys
from contextlib import contextmanager
from typing import Any

from baja_sim.cli.output import add_json_flag, emit


def register(sub: Any) -> None:
    parser = sub.add_parser("bag", help="import measured data into a bag, recover a damaged bag")
    cmds = parser.add_subparsers(dest="bag_command", metavar="ACTION", required=True)
    imp = cmds.add_parser("import", help="logger CSV export -> MCAP bag with the sensor topics")
    imp.add_argument("csv", metavar="FILE.csv")
    imp.add_argument(
        "--channels", required=True, metavar="MAP.yaml", help="channel map (e.g. config/channels/seed_edaq.yaml)"
    )
    imp.add_argument("--out", required=True, metavar="BAG", help="new bag directory (must not exist)")
    imp.add_argument(
        "--road",
        default=None,
        help=(
            "road of the drive when known (flat | bump | "
            "belgian_block[:psd|stones|mirror][,tandem_cam|rigid_disc] | iso8608:C)"
        ),
    )
    add_json_flag(imp)
    imp.set_defaults(func=import_cmd)
    rec = cmds.add_parser("recover", help="rebuild a bag without footer/metadata from its complete chunks")
    rec.add_argument("bag", metavar="BAG")
    rec.add_argument("--out", default=None, help="new bag directory (default: BAG-recovered)")
    add_json_flag(rec)
    rec.set_defaults(func=recover_cmd)


def _progress_bar():
    """A tqdm bar over the CSV's bytes on an interactive terminal, else None (no noise in logs and pipes)."""
    if not sys.stderr.isatty():
        return None, None
    from tqdm import tqdm

    bar = tqdm(total=0, unit="B", unit_scale=True, desc="bag import", file=sys.stderr)

    def update(done: int, total: int) -> None:
        bar.total = total
        bar.update(done - bar.n)

    return bar, update


@contextmanager
def _stop_signals_interrupt():
    """SIGTERM and SIGHUP (a closed terminal) clean up like Ctrl-C: no partial bag is left."""
    import signal

    def terminate(_sig, _frame):
        raise KeyboardInterrupt

    previous = {sig: signal.signal(sig, terminate) for sig in (signal.SIGTERM, signal.SIGHUP)}
    try:
        yield
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)


def import_cmd(args: argparse.Namespace) -> int:
    from baja_control.params.paths import resolve_config
    from baja_sim.bag.importer import import_csv

    bar, update = _progress_bar()
    channels = resolve_config(args.channels, key="--channels")
    try:
        with _stop_signals_interrupt():
            report = import_csv(args.csv, channels, args.out, road=args.road, progress=update)
    finally:
        if bar is not None:
            bar.close()
    emit({**report, "config": [str(channels)]}, args.json)
    return 0


def recover_cmd(args: argparse.Namespace) -> int:
    """Exit 1 when the recovered bag is not the whole of what the source claims (losses reported)."""
    from baja_sim.bag.recover import recover

    report = recover(args.bag, args.out)
    emit(report, args.json)
    if report["complete"]:
        return 0
    claimed = report["messages_claimed"]
    print(
        f"baja bag recover: kept {report['messages']} of {claimed if claimed is not None else 'an unknown number of'} "
        f"messages; {len(report['bad_chunks'])} damaged chunks, {len(report['damaged_records'])} damaged records, "
        f"{report['bytes_discarded']} bytes of an unfinished tail discarded",
        file=sys.stderr,
    )
    return 1
