"""``make demo``: the four-node graph plus recorder on the default ride scenario.

Runs the measured Belgian block at the configured speed (25 km/h) with the
controller of ``config/``, in lockstep, writes ``bags/demo-<time>/``, then prints
the ride-comfort summary computed from the bag and the path of a plot.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]

#: The study's figures for orientation (Ch. 5.2, Table 5-1 of the dissertation "Controllable
#: suspension design using magnetorheological fluid", University of Pretoria).
SEED = {
    "measured baseline (BS 6841 Wb at the CoM)": 2.1,
    "simulated baseline": 2.047,
    "optimal passive (c_fac 7.5 %)": 0.9533,
    "skyhook 1200 N s/m at c_fac 0, ideal forces": 0.8827,
    "same with the damper models in the loop": 1.02,
}


def plot(bag: Path, out: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    from baja_sim.bag.reader import read_messages
    from baja_sim.bag.trace import trace_from_bag

    trace = trace_from_bag(bag)
    cmds = [
        (m.msg.header.stamp.sec + 1e-9 * m.msg.header.stamp.nanosec, np.asarray(m.msg.current_a))
        for m in read_messages(bag, ["/control/damper_current"])
    ]
    t_cmd = np.array([c[0] for c in cmds])
    cur = np.array([c[1] for c in cmds])
    fig, ax = plt.subplots(3, 1, figsize=(10, 8), sharex=True)
    ax[0].plot(trace.time_s, trace.accel_body_mps2[:, 2], lw=0.7)
    ax[0].set_ylabel("CoM vertical accel [m/s²]")
    ax[0].set_title(f"baja graph run (simulated): {bag.name}")
    for i, name in enumerate(("FL", "FR", "RL", "RR")):
        ax[1].plot(trace.time_s, trace.damper_stroke_m[:, i] * 1e3, lw=0.7, label=name)
        ax[2].step(t_cmd, cur[:, i], where="post", lw=0.7, label=name)
    ax[1].set_ylabel("damper stroke [mm]")
    ax[2].set_ylabel("MR current [A]")
    ax[2].set_xlabel("time [s]")
    for a in ax[1:]:
        a.legend(loc="upper right", ncol=4, fontsize=8)
    for a in ax:
        a.grid(alpha=0.3)
    fig.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


def main() -> int:
    from baja_control.errors import BajaError
    from baja_sim.bag.summary import summarize
    from baja_sim.desk_graph.bringup import GraphRun, run_graph

    bag = REPO / "bags" / time.strftime("demo-%Y%m%d-%H%M%S")
    print(f"baja demo: running the graph (lockstep) on the default ride scenario -> {bag}", flush=True)
    try:
        result = run_graph(
            GraphRun(bag=bag, scenario="ride", mode="lockstep"), progress=lambda s: print(f"  {s}", flush=True)
        )
        summary = summarize(result.bag, "ride")
    except BajaError as exc:
        print(f"baja demo: error: {exc}", file=sys.stderr)
        return 2
    fig = summary["figures"]
    cmd = summary["commands"]
    print("\nRide comfort (simulated, from the bag's ground truth):")
    print(f"  BS 6841 Wb weighted RMS at the CoM : {fig['weighted_rms_wb']:.3f} m/s^2")
    print(f"  ISO 2631-1 Wk weighted RMS         : {fig['weighted_rms_wk']:.3f} m/s^2")
    print(f"  VDV (Wb)                           : {fig['vdv_wb']:.3f} m/s^1.75")
    print("  wheel vertical accel RMS FL/FR/RL/RR: " + " / ".join(f"{v:.1f}" for v in fig["wheel_rms"]) + " m/s^2")
    print("  contact loss (Fz < 10 N) FL/FR/RL/RR: " + " / ".join(f"{v:.1f}" for v in fig["contact_loss_pct"]) + " %")
    if "separation_pct" in fig:
        print("  separation (deflection <= 0)       : " + " / ".join(f"{v:.1f}" for v in fig["separation_pct"]) + " %")
    print("  mean MR current FL/FR/RL/RR        : " + " / ".join(f"{v:.2f}" for v in cmd["mean_current_a"]) + " A")
    print(
        f"  fail-safe commands                 : {cmd['failsafe_commands']}   "
        f"non-finite currents: {cmd['non_finite_currents']}"
    )
    print(
        "\nThe study's figures for orientation (m/s^2; Ch. 5.2, Table 5-1 of \"Controllable suspension design\n"
        'using magnetorheological fluid", University of Pretoria):'
    )
    for k, v in SEED.items():
        print(f"  {k:<46} {v}")
    print(
        f"\nbag: {result.bag} ({sum(t['count'] for t in summary['topics'].values())} messages, "
        f"{len(summary['topics'])} topics), graph wall time {result.wall_s:.1f} s"
    )
    print(f"plot: {plot(result.bag, result.bag / 'plots' / 'ride.png')}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
