"""``baja tyre``: PAC89 forces of the project's tyre (config/baja_razr.tir) at one operating point."""

from __future__ import annotations

import argparse
from typing import Any

from baja_sim.cli.output import add_json_flag, emit
from baja_sim.cli.parser import deprecated_aliases

CONVENTION = (
    "ISO wheel axes x forward, y left, z up: slip ratio (spin*R - vx)/|vx| > 0 driving -> fx > 0; "
    "slip angle atan(-vy/|vx|) > 0 -> fy > 0 (left) and mz < 0 (aligning); camber > 0 = top "
    "leaning left -> positive camber thrust; fz <= 0 (lift-off) -> all zero"
)


def register(sub: Any) -> None:
    parser = sub.add_parser("tyre", help="Pacejka '89 tyre forces Fx, Fy, Mz at one operating point")
    parser.add_argument("--fz-n", type=float, required=True, metavar="N", help="vertical load [N]")
    parser.add_argument("--slip-angle-deg", type=float, required=True, metavar="A", help="slip angle [deg]")
    parser.add_argument(
        "--slip-ratio", type=float, default=0.0, metavar="K", help="longitudinal slip as a fraction (0.1 = 10 %%) [1]"
    )
    parser.add_argument("--camber-deg", type=float, default=0.0, metavar="G", help="camber angle [deg]")
    parser.add_argument(
        "--tir",
        default=None,
        metavar="FILE",
        help="ADAMS PAC89 .tir file (default: config/baja_razr.tir, seed Appendix B)",
    )
    mode = parser.add_mutually_exclusive_group()
    mode.add_argument("--pure", action="store_true", help="pure-slip formulas (ignore USE_MODE combined)")
    mode.add_argument("--combined", action="store_true", help="force combined slip")
    parser.add_argument("--guard", action="store_true", help="hold Fx, Fy at their peak beyond the peak slip")
    add_json_flag(parser)
    deprecated_aliases(parser, {"--fz": "--fz-n"})
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    import math

    from baja_control.errors import ModelInputError
    from baja_sim.tyre import DEFAULT_TIR_PATH, load_tir
    from baja_sim.tyre.pac89 import pac89_forces

    for name in ("fz_n", "slip_angle_deg", "slip_ratio", "camber_deg"):
        value = getattr(args, name)
        if not math.isfinite(value):
            raise ModelInputError(f"--{name.replace('_', '-')}: value {value!r}; expected a finite number")
    if abs(args.slip_angle_deg) >= 90.0:
        raise ModelInputError(f"--slip-angle-deg: value {args.slip_angle_deg!r}; expected |A| < 90 deg")
    props = load_tir(args.tir or DEFAULT_TIR_PATH)
    combined = False if args.pure else (True if args.combined else None)
    coeffs = props.coefficient_array(combined=combined, large_slip_guard=args.guard)
    fx, fy, mz = pac89_forces(
        coeffs, args.fz_n, args.slip_ratio, math.radians(args.slip_angle_deg), math.radians(args.camber_deg)
    )
    emit(
        {
            "fx_n": float(fx),
            "fy_n": float(fy),
            "mz_nm": float(mz),
            "fz_n": args.fz_n,
            "slip_ratio": args.slip_ratio,
            "slip_angle_deg": args.slip_angle_deg,
            "camber_deg": args.camber_deg,
            "combined_slip": bool(coeffs[43] > 0.5),
            "large_slip_guard": args.guard,
            "rolling_resistance_n": -props.rolling_resistance * max(args.fz_n, 0.0),
            "tir_file": props.source_file,
            "convention": CONVENTION,
        },
        args.json,
    )
    return 0
