"""The figures of the dissertation's Ch. 5 that the report puts beside ours.

Source: "Controllable suspension design using magnetorheological fluid", University of
Pretoria (Ch. 5.2-5.4, Table 5-1); simulated with the ADAMS model unless marked measured.
"""

from __future__ import annotations

#: How user-facing text names the source.
CITATION = '"Controllable suspension design using magnetorheological fluid" (University of Pretoria)'

#: name -> (value, where it stands). Units: Wb and wheel RMS [m/s^2], gains [N s/m], c_fac [1],
#: yaw rate [deg/s], angles [deg], accelerations [g].
FIGURES: dict[str, tuple[float, str]] = {
    "ride_baseline_measured": (2.1, "Ch. 5.2.1 measured Wb"),
    "ride_baseline_sim": (2.047, "Ch. 5.2.2.1 simulated baseline Wb"),
    "passive_opt_c_fac": (0.075, "Ch. 5.2.2.1"),
    "passive_opt_wb": (0.9533, "Ch. 5.2.2.1"),
    "passive_20_wb": (1.028, "Ch. 5.4"),
    "skyhook_opt_gain": (1200.0, "Ch. 5.2.2.1"),
    "skyhook_opt_c_fac": (0.0, "Ch. 5.2.2.1"),
    "skyhook_opt_wb": (0.8827, "Ch. 5.2.2.1"),
    "skyhook_model_wb": (1.02, "Ch. 5.2.3 polynomial + Kwok in the loop"),
    "groundhook_opt_wb": (1.094, "Ch. 5.2.2.2 at G = 400, c_fac = 0"),
    "groundhook_opt_gain": (400.0, "Ch. 5.2.2.2"),
    "groundhook_full_4000_wb": (2.575, "Ch. 5.2.2.2 full passive + G 4000"),
    "groundhook_full_4000_wheel_rr": (29.0, "Ch. 5.2.2.2"),
    "wheel_rr_passive_opt": (38.73, "Ch. 5.2.2.1"),
    "wheel_rr_skyhook_opt": (39.06, "Ch. 5.2.2.1"),
    "wheel_rr_baseline": (31.25, "Ch. 5.2.2.1"),
    "slc_baseline_yaw_rate": (62.0, "Ch. 5.3.2.1"),
    "slc_baseline_yaw": (35.0, "Ch. 5.3.2.1"),
    "slc_baseline_ax_g": (0.60, "Ch. 5.3.2.1"),
    "slc_baseline_ay_g": (0.91, "Ch. 5.3.2.1"),
    "slc_20_yaw_rate": (88.0, "Ch. 5.3.2.1"),
    "slc_20_yaw": (50.0, "Ch. 5.3.2.1"),
    "slc_20_ay_g": (1.0, "Ch. 5.3.2.1 (> 1 g)"),
    "slc_model_roll": (30.0, "Ch. 5.3.3.2 (second roll almost -30 deg)"),
}

#: name -> ((FL, FR, RL, RR), where it stands); contact loss in % of the run.
PER_WHEEL_FIGURES: dict[str, tuple[tuple[float, float, float, float], str]] = {
    "slc_baseline_contact_loss": ((0.0, 6.0, 6.0, 12.0), "Ch. 5.3.3.1 (FL, FR, RL, RR)"),
    "slc_50_8000_contact_loss": ((0.0, 0.0, 6.0, 0.0), "Ch. 5.3.3.1"),
}


def value(name: str) -> float:
    """The figure ``name`` of :data:`FIGURES` (its value only)."""
    return FIGURES[name][0]
