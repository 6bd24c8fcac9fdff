"""``baja bag import`` (logger CSV -> bag) and ``baja bag recover`` (bag whose writer was killed)."""

from __future__ import annotations

import argparse
import sys
from contextlib import contextmanager
from typing import Any

from baja_sim.cli.output import add_json_flag, emit


def register(sub: Any) -> None:
    parser = sub.add_parser("bag", help="import, recover, describe or plot a bag")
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
    info = cmds.add_parser("info", help="what a bag holds: files, span, topics with rates and QoS, recorder account")
    info.add_argument("bag", metavar="BAG")
    add_json_flag(info)
    info.set_defaults(func=info_cmd)
    plot = cmds.add_parser("plot", help="one PNG per topic, a panel per numeric field with its unit")
    plot.add_argument("bag", metavar="BAG")
    plot.add_argument("--out", required=True, metavar="DIR", help="directory for the figures")
    plot.add_argument("--topic", action="append", default=None, help="a topic to plot (repeatable; default: all)")
    add_json_flag(plot)
    plot.set_defaults(func=plot_cmd)


def _size(n: int) -> str:
    """``n`` bytes as a person reads them: 512 B, 1.9 kB, 733.0 kB, 2.1 MB."""
    if n < 1000:
        return f"{n} B"
    value = float(n)
    for unit in ("kB", "MB", "GB"):
        value /= 1000.0
        if value < 1000.0 or unit == "GB":
            break
    return f"{value:.1f} {unit}"


def info_cmd(args: argparse.Namespace) -> int:
    """Exit 0 for a bag that passes the integrity check, 1 for one that does not (still described)."""
    from baja_sim.bag.info import bag_info

    info = bag_info(args.bag)
    if args.json:
        emit(info.to_dict(), True)
        return 0 if info.integrity == "ok" else 1
    print(f"bag        {info.path}")
    print("files      " + ", ".join(f"{name} ({_size(size)})" for name, size in info.files))
    print(f"span       {info.duration_s:.3f} s from {info.start_s:.3f} s (log time)")
    print(f"messages   {info.messages}")
    print(f"integrity  {info.integrity}")
    if info.recorder is None:
        print("recorder   no recorder_report.yaml: not written by the recorder (imported or converted)")
    else:
        r = info.recorder
        state = "complete" if r.complete else f"INCOMPLETE: {r.incomplete_reason}"
        print(f"recorder   {state}; {r.messages_total} messages written, {r.lost_total} lost")
    rows = [("topic", "type", "messages", "rate", "reliability")]
    rows += [
        (t.name, t.msgtype, str(t.messages), "-" if t.rate_hz is None else f"{t.rate_hz:.1f} Hz", t.reliability)
        for t in info.topics
    ]
    widths = [max(len(row[i]) for row in rows) for i in range(4)]
    for row in rows:
        print("  " + "  ".join(c.ljust(w) for c, w in zip(row[:4], widths, strict=True)) + "  " + row[4])
    return 0 if info.integrity == "ok" else 1


def plot_cmd(args: argparse.Namespace) -> int:
    from baja_sim.bag.plot import plot_bag

    files = plot_bag(args.bag, args.out, args.topic)
    if args.json:
        emit({"files": files}, True)
    else:
        print(f"wrote {len(files)} figures to {args.out}:")
        for f in files:
            print(f"  {f}")
    return 0


def _progress_bar(quiet: bool = False):
    """A tqdm bar over the CSV's bytes on an interactive terminal, else None (no noise in logs
    and pipes, nothing with ``--quiet``)."""
    if quiet or not sys.stderr.isatty():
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

    bar, update = _progress_bar(args.quiet)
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
