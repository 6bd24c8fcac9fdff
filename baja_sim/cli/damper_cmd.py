"""``baja damper table|fit|inverse|plot``: the MR damper models of the seed's Ch. 3."""

from __future__ import annotations

import argparse
from typing import Any

from baja_sim.catalogue import DAMPER_MODELS
from baja_sim.cli.output import add_json_flag, emit
from baja_sim.cli.parser import deprecated_aliases

MODEL_CHOICES = DAMPER_MODELS


def register(subparsers: Any) -> None:
    p = subparsers.add_parser("damper", help="MR damper models: fit, compare, invert (seed Ch. 3)")
    sub = p.add_subparsers(dest="damper_command", metavar="ACTION")

    t = sub.add_parser("table", help="fit every model on SYNTHETIC reference-damper data; seed figures beside ours")
    t.add_argument("--quick", action="store_true", help="short signals and 3 random levels (for tests)")
    t.add_argument("--out", metavar="DIR", help="also write the SYNTHETIC test runs as CSV files (for `fit`)")
    add_json_flag(t)
    deprecated_aliases(t, {"--save-data": "--out"})
    t.set_defaults(func=_table)

    f = sub.add_parser("fit", help="fit one model to a CSV (time_s,displacement_m,current_a,force_n)")
    f.add_argument("--model", required=True, choices=MODEL_CHOICES)
    f.add_argument("--data", required=True, help="development CSV")
    f.add_argument("--test", help="test CSV (evaluated with the fitted model)")
    f.add_argument("--order", type=int, default=None, help="polynomial order (default 7, split 8)")
    f.add_argument(
        "--split",
        choices=("acceleration", "displacement"),
        default="acceleration",
        help="selector of polynomial_split (default acceleration)",
    )
    f.add_argument(
        "--velocity-method",
        choices=("central", "backward"),
        default="central",
        help="velocity from displacement (default central; the seed used backward)",
    )
    f.add_argument(
        "--period-tolerance",
        type=float,
        default=None,
        metavar="FRACTION",
        help="accepted jitter of a time stamp about the fitted grid as a fraction of the mean period, "
        "a period may deviate by twice this (default 0.2: "
        "rounded logger stamps pass, a lost sample does not); the fit uses the regular grid "
        "fitted to the stamps",
    )
    f.add_argument("--seed", type=int, default=0, help="seed of the random starts of the Bouc-Wen search (default 0)")
    add_json_flag(f)
    f.set_defaults(func=_fit)

    i = sub.add_parser(
        "inverse", help="current for a desired force (seed eq. 21, Table 3-14) and the deliverable force"
    )
    i.add_argument(
        "--model",
        default="polynomial",
        choices=("polynomial", "polynomial_plain"),
        help="polynomial = Table 3-14 (split by acceleration sign), polynomial_plain = Table 3-12",
    )
    i.add_argument("--velocity-mps", type=float, required=True, help="damper velocity [m/s], extension positive")
    i.add_argument("--force-n", type=float, required=True, help="desired force [N], tension positive")
    i.add_argument("--displacement-m", type=float, default=0.0, help="stroke [m] for the 0 A Kwok off state")
    i.add_argument(
        "--acceleration-mps2", type=float, default=0.0, help="piston acceleration [m/s^2] (its sign picks the set)"
    )
    add_json_flag(i)
    deprecated_aliases(
        i,
        {
            "--velocity": "--velocity-mps",
            "--force": "--force-n",
            "--displacement": "--displacement-m",
            "--acceleration": "--acceleration-mps2",
        },
    )
    i.set_defaults(func=_inverse)

    pl = sub.add_parser("plot", help="force-displacement/velocity loops and model overlays as PNG (SYNTHETIC data)")
    pl.add_argument("--out", required=True, help="output directory")
    pl.add_argument("--quick", action="store_true", help="shorter signals")
    add_json_flag(pl)
    pl.set_defaults(func=_plot)
    p.set_defaults(func=lambda a: (p.print_help(), 2)[1])


def _table(args: argparse.Namespace) -> int:
    import sys

    from baja_sim.damper_lab import study

    cfg = study.StudyConfig.quick() if args.quick else study.StudyConfig()
    rows, _ = study.run_table(cfg, progress=not args.quiet, save_dir=args.out)
    if args.json:
        emit(rows, True)
        return 0
    out = sys.stdout
    out.write(
        "MR damper models on SYNTHETIC reference-damper data (seed figures: real RD-8041-1)\n"
        "development 'seed' = the seed's own parameter table evaluated on our synthetic data\n"
    )
    out.write(f"{'model':<30}{'development':<12}{'test':<10}{'RMS [N]':>10}{'NRMS [%]':>10}{'seed NRMS [%]':>15}\n")
    for r in rows:
        seed = "-" if r["seed_nrms_pct"] is None else f"{r['seed_nrms_pct']:.2f}"
        out.write(
            f"{r['model']:<30}{r['development_signal']:<12}{r['test_signal']:<10}"
            f"{r['rms_n']:>10.2f}{r['nrms_pct']:>10.2f}{seed:>15}\n"
        )
    if args.out:
        out.write(f"wrote  the SYNTHETIC test runs as CSV files (for `baja damper fit`) into {args.out}\n")
    return 0


def _load(path: str, args: argparse.Namespace):
    from baja_control.damper import fitting, io
    from baja_control.damper.timebase import PERIOD_TOLERANCE

    d = io.read_csv(path)
    tol = PERIOD_TOLERANCE if args.period_tolerance is None else args.period_tolerance
    return fitting.prepare(
        d["time_s"],
        d["displacement_m"],
        d["current_a"],
        d["force_n"],
        velocity=args.velocity_method,
        name=path,
        lines=d["line"],
        period_tolerance=tol,
    )


def _time_base(s) -> dict[str, Any]:
    return {
        "period_s": s.dt_s,
        "sample_rate_hz": 1.0 / s.dt_s,
        "max_stamp_deviation_s": s.max_stamp_deviation_s,
        "time": "least-squares regular grid through the file's time stamps",
    }


def _fit(args: argparse.Namespace) -> int:
    import sys

    from baja_control.damper import fitting

    series = _load(args.data, args)
    time_base = _time_base(series)
    kw: dict[str, Any] = {}
    if args.model == "bouc_wen":
        kw["seed"] = args.seed
    if args.model in fitting.CURRENT_DEPENDENT_MODELS:
        several = fitting.current_levels([series]).size > 1
        series = fitting.split_by_current(series, fitting.MIN_PIECE_SAMPLES) if several else [series]
        if args.model == "polynomial":
            kw["order"] = args.order or 7
        if args.model == "polynomial_split":
            kw["order"] = args.order or 8
            kw["split"] = args.split
    res = fitting.fit_model(args.model, series, progress=not args.quiet and sys.stderr.isatty(), **kw)
    out: dict[str, Any] = {
        "model": args.model,
        "parameters": res.parameters,
        "rms_n": res.rms_n,
        "nrms_pct": res.nrms_pct,
        "optimiser": res.optimiser.to_mapping() if res.optimiser is not None else None,
        "time_base": time_base,
    }
    if args.test:
        test = _load(args.test, args)
        out["test_time_base"] = _time_base(test)
        if args.model in fitting.CURRENT_DEPENDENT_MODELS and fitting.current_levels([test]).size > 1:
            test = fitting.split_by_current(test, fitting.MIN_PIECE_SAMPLES)
        rms, nrms, _ = fitting.evaluate(res.model, test)
        out["test_rms_n"], out["test_nrms_pct"] = rms, nrms
    emit(out, args.json)
    return 0


def _inverse(args: argparse.Namespace) -> int:
    from baja_control.damper import presets
    from baja_control.damper.inverse import CurrentCommand
    from baja_control.damper.models import PolynomialModel

    if args.model == "polynomial":
        model, src = presets.seed_polynomial_model(), "seed Table 3-14 (split by acceleration sign)"
    else:
        table = presets.polynomial_table_3_12().models[presets.ALL_CURRENTS]
        assert isinstance(table, PolynomialModel)  # Table 3-12 is one polynomial for all currents
        model, src = table, "seed Table 3-12"
    cmd = CurrentCommand(model, presets.seed_off_state_model())
    sel = args.acceleration_mps2 if model.split == "acceleration" else args.displacement_m
    current, force = cmd(args.force_n, args.velocity_mps, sel, args.displacement_m)
    raw = model._sums(args.velocity_mps, sel)
    unclamped = (args.force_n - float(raw[0])) / float(raw[1]) if float(raw[1]) != 0 else float("nan")
    emit(
        {
            "model": args.model,
            "source": src,
            "velocity_mps": args.velocity_mps,
            "force_demand_n": args.force_n,
            "current_a": float(current),
            "deliverable_force_n": float(force),
            "unclamped_current_a": unclamped,
            "clamped": bool(abs(unclamped - float(current)) > 1e-12),
            "off_state": args.force_n == 0.0,
            "coefficient_set": _coefficient_set(model.split, sel),
        },
        args.json,
    )
    return 0


def _coefficient_set(split: str, selector: float) -> str:
    """Which of the polynomial's coefficient sets answered, and the sign that chose it (a 0 counts
    as positive, as in the model), so a user sees what an omitted --acceleration-mps2 assumed."""
    if split == "none":
        return "the one set (no split)"
    option = "--acceleration-mps2" if split == "acceleration" else "--displacement-m"
    sign = "positive" if selector >= 0 else "negative"
    return f"{split} {sign} set ({option} {selector:g}{'; 0 counts as positive' if selector == 0 else ''})"


def _plot(args: argparse.Namespace) -> int:
    from baja_sim.damper_lab.plots import make_plots

    files = make_plots(args.out, quick=args.quick)
    emit({"files": files}, args.json)
    return 0
