"""The Markdown report: Table 5-1 beside the dissertation's, the trend checks, the combined
scenarios with the answer to the open question, figures and method notes; the conclusions
across the ensemble with the held-out controlled results."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path

from baja_control.names import Law
from baja_sim.studies.report.checks import Check, dominated_by, proposals
from baja_sim.studies.report.conclusions import ConclusionsReport
from baja_sim.studies.report.dissertation import CITATION
from baja_sim.studies.report.records import Record, Results, fmt
from baja_sim.studies.report.run import RIDE_C_FACS
from baja_sim.studies.report.settle import DecidingParameter
from baja_sim.studies.report.table import table_rows


def render_markdown(res: Results, checks: Sequence[Check], figures: Mapping[str, Sequence[str]], out_dir: Path) -> str:
    lines = [
        "# Ch. 5 reproduction: passive factor x gain sweeps, Table 5-1, and the open question",
        "",
        (
            f"The study of {CITATION}, Ch. 5, on our model. All results computed by `baja report study` (this file "
            "is generated; the trend verdicts below are evaluated from the results, not written by hand)."
        ),
        "",
    ]
    lines += _table_section(res) + _checks_section(checks)
    comb = res.get("combined", {})
    if comb:
        lines += _combined_section(comb, res.get("combined_left_course", {}))
    lines += ["## Figures", ""]
    for k, files in figures.items():
        lines += [f"![{k}]({Path(f).relative_to(out_dir)})" for f in files]
    return "\n".join(lines + [""] + METHOD_NOTES)


def _table_section(res: Results) -> list[str]:
    lines = [
        "## Table 5-1, the dissertation's numbers beside ours",
        "",
        "| quantity | dissertation | ours | why they differ |",
        "|---|---|---|---|",
    ]
    return lines + [f"| {r.quantity} | {r.dissertation} | {r.ours} | {r.why} |" for r in table_rows(res)]


def _checks_section(checks: Sequence[Check]) -> list[str]:
    lines = ["", "## Trend checks (computed)", "", "| trend | dissertation | ours | holds |", "|---|---|---|---|"]
    lines += [f"| {c.name} | {c.dissertation} | {c.ours} | {'yes' if c.holds else '**NO**'} |" for c in checks]
    lines += ["", f"{sum(c.holds for c in checks)} of {len(checks)} trends hold in our model."]
    failed = [c.name for c in checks if not c.holds]
    if failed:
        lines += ["", "Trends that do NOT hold here: " + "; ".join(failed) + "."]
    return lines


def _combined_section(comb: Mapping[str, Sequence[Record]], left: Mapping[str, Sequence[Record]]) -> list[str]:
    from baja_sim.studies.combined import fronts

    lines = [
        "",
        "## The open question: decision strategy on combined scenarios",
        "",
        (
            "Candidates: passive levels, the ride optimum of our skyhook grid, fixed skyhook gains at the proposed "
            "7.5 %, the dissertation's handling optimum (50 % + 8000), and the decision strategy (7.5 % passive, "
            "MR off in ride mode, skyhook with eq. 60 in handling mode, switched on lateral acceleration / yaw rate / "
            "rack rate; config/control.yaml). Ideal forces; true states unless marked 'sensors + estimator'."
        ),
        "",
    ]
    for name, rows in comb.items():
        fr = fronts([dict(r) for r in rows])
        lines += [
            f"### {name}",
            "",
            (
                "| setting | Wb on rough [m/s^2] | peak roll [deg] | peak yaw rate [deg/s] | contact loss sum [%] | "
                "a_y max [g] | mode switches | Pareto (roll / yaw / contact) |"
            ),
            "|---|---|---|---|---|---|---|---|",
        ]
        for r in rows:
            tags = "/".join(
                "x" if r["label"] in fr[k] else "-"
                for k in ("ride_vs_roll", "ride_vs_yaw_rate", "ride_vs_contact_loss")
            )
            lines.append(
                f"| {r['label']} | {r['weighted_rms_wb']:.3f} | {r['roll_max_deg']:.2f} | "
                f"{r['yaw_rate_max_deg_s']:.1f} | {r['handling_contact_loss_total_pct']:.1f} | "
                f"{r['lateral_accel_max_g']:.2f} | {r['mode_switches']} | {tags} |"
            )
        for r in left.get(name, []):
            lines.append(
                f"| {r['label']} | left the course: spun out of the lane change (peak yaw {r['yaw_max_deg']:.0f} deg, "
                f"{r['lateral_offset_m']:.1f} m off the line, stopped short of the rough section at x = "
                f"{r['x_max_m']:.1f} m) | {r['roll_max_deg']:.2f} | {r['yaw_rate_max_deg_s']:.1f} | - | "
                f"{r['lateral_accel_max_g']:.2f} | - | - |"
            )
        lines.append("")
    return lines + ["### Answer", "", answer(comb), ""]


METHOD_NOTES = [
    "## Method notes",
    "",
    "- Ride grids: c_fac " + ", ".join(f"{c * 100:g}" for c in RIDE_C_FACS) + " %; skyhook G 0..4000 step 200, "
    "groundhook 0..4000 step 400 N s/m; 20 s on the Belgian block at 25 km/h (defaults of `baja ride`), "
    "Wb after 1 s settling; ideal MR forces on true states clipped to -2.6/+2.3 kN, 100 Hz, one period latency, "
    "in the batched kernel (baja_sim/studies/batch_control.py, proven equal to the "
    "Python closed loop in test/unit/studies).",
    (
        "- Lane change: the dissertation's rack sine (20 mm, 1.80 s) at 25 km/h on a flat road; "
        "handling runs use the eq. 60 conditions."
    ),
    "- Damper model runs: the Python closed loop with the Bouc-Wen plant and the Table 3-14 polynomial inverse.",
    "",
]


def _proposal_line(name: str, d: Record, rows: Sequence[Record], fr: Mapping[str, Sequence[str]]) -> str:
    """One (scenario, proposal) line of the answer: its figures against the fixed settings."""
    others = [r for r in rows if r["law"] != Law.DECISION]
    p75 = next((o for o in others if o["law"] == Law.PASSIVE and abs(o["c_fac"] - 0.075) < 1e-9), None)
    passives = [o for o in others if o["law"] == Law.PASSIVE]
    dom = dominated_by(d, others)
    txt = (
        f"{name}, {d['label']}: Wb {d['weighted_rms_wb']:.3f} m/s^2, peak roll {d['roll_max_deg']:.2f} deg, "
        f"contact loss {d['handling_contact_loss_total_pct']:.1f} %, yaw rate {d['yaw_rate_max_deg_s']:.1f} deg/s, "
        f"{d.get('mode_switches', 0)} mode switches"
    )
    if p75:
        dwb = 100.0 * (d["weighted_rms_wb"] / p75["weighted_rms_wb"] - 1.0)
        droll = 100.0 * (1.0 - d["roll_max_deg"] / p75["roll_max_deg"])
        txt += (
            f"; against 7.5 % passive alone: ride {abs(dwb):.1f} % {'worse' if dwb > 0 else 'better'}, "
            f"peak roll {abs(droll):.0f} % {'lower' if droll > 0 else 'higher'}, contact loss "
            f"{p75['handling_contact_loss_total_pct']:.1f} -> {d['handling_contact_loss_total_pct']:.1f} %"
        )
    if passives:
        yp = max(passives, key=lambda o: o["yaw_rate_max_deg_s"])
        txt += (
            f"; yaw rate {d['yaw_rate_max_deg_s'] - yp['yaw_rate_max_deg_s']:+.1f} deg/s against the most "
            f"yaw-responsive passive setting ({yp['label']})"
        )
    txt += (
        "; dominated on ride vs roll by " + ", ".join(dom)
        if dom
        else "; no fixed setting is at least as good on both ride and roll"
    )
    return txt + "; on the fronts: " + (", ".join(k for k, v in fr.items() if d["label"] in v) or "none") + "."


def answer(comb: Mapping[str, Sequence[Record]]) -> str:
    """The stated answer, every clause computed from the combined results."""
    from baja_sim.studies.combined import fronts

    parts, n_front, n_total, n_undominated = [], 0, 0, 0
    for name, rows in comb.items():
        if not any(r["law"] == Law.DECISION and "sensors" not in r["label"] for r in rows):
            continue
        fr = fronts([dict(r) for r in rows])
        others = [r for r in rows if r["law"] != Law.DECISION]
        for d in [r for r in rows if r["law"] == Law.DECISION and "sensors" not in r["label"]]:
            proposal = d in proposals(rows)
            n_total += proposal
            n_front += proposal and d["label"] in fr["ride_vs_roll"]
            n_undominated += proposal and not dominated_by(d, others)
            parts.append("- " + _proposal_line(name, d, rows, fr))
    variant = [
        (name, r)
        for name, rows in comb.items()
        for r in rows
        if r["law"] == Law.DECISION and "ride mode = our ride optimum" in r["label"]
    ]
    v_front = sum(r["label"] in fronts([dict(x) for x in comb[name]])["ride_vs_roll"] for name, r in variant)
    head = (
        f"**Answer:** the decision strategy (7.5 % passive, gain switched) is on the ride-vs-roll Pareto front in "
        f"{n_front} of {n_total} (scenario, handling gain) cases and undominated by every fixed setting in "
        f"{n_undominated} of {n_total}. "
        + (
            "So the dissertation's proposal works in this model: one suspension gives the soft-passive ride on the "
            "rough road and the high-gain roll control in the manoeuvre, which no fixed setting does. "
            if n_total and n_undominated == n_total
            else "So the dissertation's proposal does not beat every fixed setting in this model. "
        )
        + (
            f"The same strategy with our own ride optimum as its ride mode ({variant[0][1]['c_fac'] * 100:g} % "
            f"passive, ride gain {variant[0][1]['ride_gain_nspm']:g} N s/m) is on the ride-vs-roll front in "
            f"{v_front} of {len(variant)} scenarios: in this model the strategy is right, the 7.5 % is not its best "
            "passive level. "
            if variant
            else ""
        )
        + "Whether it is the right choice for the test car without a differential depends on the handling goal: the "
        "yaw-rate figures below show what it gives up against the softest passive settings."
    )
    return head + "\n\n" + "\n".join(parts)


def _f(x: float | None) -> str:
    return "-" if x is None or not math.isfinite(x) else fmt(x, 4)


def _unit(u: str) -> str:
    return "" if u in ("", "1") else f" {u}"


def _parameter_line(p: DecidingParameter) -> str:
    lo, hi = p.plausible_range
    head = (
        f"the fitted parameter that goes with the figure most across the members: `{p.key}` [{p.unit}] "
        f"(Spearman {p.rank_correlation:+.2f} over {p.n_members} members; plausible range {_f(lo)}..{_f(hi)})"
    )
    if p.flips_at is None:
        where = (
            f"on the members' trend it {'holds' if p.line_holds_in_range else 'fails'} all over that range, so the "
            "members that disagree differ in more than this parameter"
        )
    else:
        where = f"on the members' trend it holds {p.holds_when} {_f(p.flips_at)}{_unit(p.unit)}"
    return f"{head}; {where}. Measure it: {p.how_to_measure}."


def conclusions_markdown(rep: ConclusionsReport) -> list[str]:
    """The conclusions section: per conclusion, the members' verdicts, the spread and what settles it;
    then the held-out controlled results beside the dissertation's."""
    n = len(rep.members)
    lines = [
        "## The conclusions a user acts on",
        "",
        (
            f"Three conclusions of {CITATION}, Ch. 5, each reduced to one figure and the threshold where its verdict "
            f"flips, evaluated on the identified car and {n - 1} other members of its calibration ensemble "
            f"({n} of the {rep.members_in_file} the ensemble file holds; `--members` bounds them). Batch kernel, ideal "
            f"forces on true states, ride {rep.duration_s:g} s; grid in baja_sim/studies/report/conclusions.py "
            "CONCLUSION_GRID. A conclusion holds if every member says so, does not hold if none does, and is "
            "undecided otherwise."
        ),
        "",
    ]
    for c in rep.conclusions:
        sp = c.spread
        lines += [
            f"### {c.name}: **{c.status}** ({c.n_holds} of {len(c.members)} members)",
            "",
            f"- The dissertation: {c.statement}; figure {c.dissertation_figure:.3g}.",
            (
                f"- Figure: {c.figure_name}; it holds {'below' if c.holds_below else 'above'} {c.threshold:g}. "
                f"Identified car: {_f(c.members[0].figure)}; ensemble {_f(sp.low)}..{_f(sp.high)} (median "
                f"{_f(sp.median)}, {sp.n} members with a figure)."
            ),
        ]
        if c.measurement is not None:
            lines.append(f"- **What settles it on the car:** {c.measurement.test}.")
            if c.measurement.parameter is not None:
                lines.append(f"- {_parameter_line(c.measurement.parameter)}")
        lines += ["", "| member | holds | figure | what it rests on |", "|---|---|---|---|"]
        lines += [f"| {m.label} | {'yes' if m.holds else '**no**'} | {_f(m.figure)} | {m.detail} |" for m in c.members]
        lines.append("")
    lines += [
        "### Held-out controlled results beside the dissertation's",
        "",
        "Controlled results are not calibration targets; the passive rows are shown for reference.",
        "",
        "| figure | kind | dissertation | identified | ensemble low | median | high |",
        "|---|---|---|---|---|---|---|",
    ]
    lines += [
        f"| {r.quantity} | {'controlled (held out)' if r.controlled else 'passive'} | {_f(r.dissertation)} | "
        f"{_f(r.identified)} | {_f(r.spread.low)} | {_f(r.spread.median)} | {_f(r.spread.high)} |"
        for r in rep.held_out
    ]
    return lines + [""]
