"""Plots a person reads: a unit on every y axis, a legend wherever lines share a panel, the law
and the car in the title, the manoeuvre's cones and reference line in the path plot, the
sweep's c_fac axis in the option's 0..1."""

from __future__ import annotations

import re
from types import SimpleNamespace

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pytest

from baja_sim.maneuvers import VEHICLE_WIDTH_M, handling

UNIT = re.compile(r"\[[^\]]+\]")


def _data_lines(ax):
    return [ln for ln in ax.get_lines() if len(ln.get_xdata()) > 1]


def assert_readable(fig, name: str = "") -> None:
    """Every axes with data has a ylabel with a unit in brackets; several lines: a legend."""
    for ax in fig.axes:
        if ax.get_label() == "<colorbar>":
            continue
        if not (ax.get_lines() or ax.collections):
            continue
        assert UNIT.search(ax.get_ylabel()), (name, ax.get_ylabel())
        if len(_data_lines(ax)) > 1:
            assert ax.get_legend() is not None, (name, ax.get_ylabel())


def _trace(n: int = 400):
    t = np.linspace(0.0, 4.0, n)
    four = np.column_stack([np.sin(t + k) for k in range(4)])
    three = np.column_stack([np.cos(t + k) for k in range(3)])
    pos = np.column_stack([7.0 * t, 0.5 * np.sin(t), np.zeros(n)])
    return SimpleNamespace(
        time_s=t,
        accel_body_mps2=three,
        euler_rad=0.01 * three,
        wheel_travel_m=0.01 * four,
        tyre_vertical_force_n=600.0 + 100.0 * four,
        position_m=pos,
        angular_velocity_body_radps=0.1 * three,
    )


TITLE = "handling single_lane_change, car vehicle.yaml: skyhook law, G 4000 N s/m, ideal damper, sensors estimator"


def test_the_ride_figures_have_units_legends_and_name_law_and_car():
    from baja_sim.cli.ride_cmd import trace_figures

    figures = trace_figures(_trace(), TITLE)
    try:
        assert [n for n, _ in figures] == ["time_histories.png", "path_rates.png"]
        for name, fig in figures:
            assert_readable(fig, name)
            assert "skyhook law" in fig._suptitle.get_text() and "vehicle.yaml" in fig._suptitle.get_text()
        # one tyre-load panel per corner, each labelled with its corner
        labels = [ax.get_ylabel() for ax in figures[0][1].axes]
        assert [lab for lab in labels if "Fz" in lab] == ["FL Fz [N]", "FR Fz [N]", "RL Fz [N]", "RR Fz [N]"]
        legends = [ax.get_legend() for ax in figures[0][1].axes if ax.get_legend() is not None]
        texts = [[t.get_text() for t in lg.get_texts()] for lg in legends]
        assert ["roll", "pitch"] in texts and ["FL", "FR", "RL", "RR"] in texts
    finally:
        plt.close("all")


def _cones(fig):
    found = [ln for ax in fig.axes for ln in ax.get_lines() if ln.get_gid() == "cones"]
    assert len(found) == 1
    return np.asarray(found[0].get_xydata())


def test_the_lane_change_path_plot_shows_the_cones_and_the_reference():
    from baja_sim.cli.ride_cmd import trace_figures

    course = handling("single_lane_change").course
    fig = trace_figures(_trace(), TITLE, course)[1][1]
    try:
        assert_readable(fig)
        xy = _cones(fig)
        np.testing.assert_allclose(xy, np.asarray(course.cones_m))
        # the seed's 4 m lane offset (Ch. 5.3.2): the target lane's gate centred 4 m to the left
        b = VEHICLE_WIDTH_M
        entry = sorted(set(np.round(xy[xy[:, 1] < 2.0][:, 1], 9)))
        target = sorted(set(np.round(xy[xy[:, 1] > 2.0][:, 1], 9)))
        assert entry == pytest.approx([-(1.1 * b + 0.25) / 2, (1.1 * b + 0.25) / 2])
        assert target == pytest.approx([4.0 - (b + 1) / 2, 4.0 + (b + 1) / 2])
        ref = [ln for ln in fig.axes[0].get_lines() if ln.get_label() == "reference"]
        assert len(ref) == 1 and max(ref[0].get_ydata()) == pytest.approx(4.0)
    finally:
        plt.close("all")


def test_the_slalom_and_double_lane_change_courses_come_from_their_paths():
    slalom = handling("slalom")
    xy = np.asarray(slalom.course.cones_m)
    np.testing.assert_allclose(xy, [(15.0 + 7.5 * k, 0.0) for k in range(5)])  # seed Ch. 4.5.2: 5 cones 7.5 m apart
    beside = slalom.path.y_at(xy[:, 0])
    np.testing.assert_allclose(np.abs(beside), 1.0, atol=1e-9)  # the sine's extreme beside each cone
    assert np.all(np.diff(np.sign(beside)) != 0)  # alternating sides
    dlc = handling("double_lane_change")
    cones = np.asarray(dlc.course.cones_m)
    # every cone of a gate is off the reference line by half its lane's width
    for x, y in cones:
        assert abs(y - float(dlc.path.y_at(x))) > 0.5 * (1.1 * VEHICLE_WIDTH_M + 0.25) - 1e-6


def _handling_records(tmp_path, n: int = 2):
    tr = _trace()
    records = []
    for k in range(n):
        f = f"trace_{k}.npz"
        np.savez(tmp_path / f, **{key: getattr(tr, key) for key in vars(tr)})
        records.append({"c_fac": 0.2 + 0.3 * k, "gain_nspm": 4000.0, "trace_file": f})
    return records


@pytest.fixture
def captured(monkeypatch):
    from baja_sim.studies import figures

    figs = []

    def keep(fig, path, tool="sweep", option="--out"):
        figs.append((path.name, fig))
        return str(path)

    monkeypatch.setattr(figures, "_save", keep)
    yield figs
    plt.close("all")


def test_the_sweep_handling_figures_are_readable_and_draw_the_course(tmp_path, captured):
    from baja_sim.studies.figures import handling_figures

    course = handling("single_lane_change").course
    handling_figures(_handling_records(tmp_path), tmp_path, tmp_path, "slc skyhook, car vehicle.yaml", course=course)
    assert len(captured) == 5
    for name, fig in captured:
        assert_readable(fig, name)
    path_fig = dict(captured)["handling_path.png"]
    np.testing.assert_allclose(_cones(path_fig), np.asarray(course.cones_m))


def test_the_sweep_heatmap_axis_is_c_fac_as_the_option_takes_it(tmp_path, captured):
    from baja_sim.studies.figures import ride_figures

    records = [
        {
            "c_fac": c,
            "gain_nspm": g,
            "weighted_rms_wb": 1.0 + c + g / 1e4,
            "wheel_rms_lp20hz": [20.0, 21.0, 22.0, 23.0 + c],
        }
        for c in (0.0, 0.075, 0.5, 1.0)
        for g in (0.0, 1200.0)
    ]
    ride_figures(records, tmp_path, "ride skyhook, car vehicle.yaml")
    assert len(captured) == 2
    for name, fig in captured:
        heat = fig.axes[0]
        assert "c_fac [1]" in heat.get_ylabel()
        lo, hi = heat.get_ylim()
        assert -0.5 <= lo < 0.0 + 0.1 and 1.0 <= hi <= 1.5, (lo, hi)  # 0..1, not 0..100 %
        best = next(ln for ln in heat.get_lines() if ln.get_marker() == "*")
        assert best.get_ydata()[0] == 0.0  # the smallest Wb of the records is at c_fac 0
        assert_readable(fig, name)


def test_the_validation_plots_have_units_and_the_rms_error_with_its_unit(tmp_path, monkeypatch):
    from baja_sim.bag.validate import ValidationResult, channel_metrics, plot_overlays

    t = np.linspace(0.0, 2.0, 201)
    names = ("damper_stroke_fl", "damper_stroke_fr", "gyro_roll_rate")
    measured = {n: np.sin(3 * t + k) for k, n in enumerate(names)}
    simulated = {n: 1.1 * v for n, v in measured.items()}
    metrics = {n: channel_metrics(t, measured[n], simulated[n]) for n in names}
    result = ValidationResult(t, measured, simulated, metrics, {"bag": str(tmp_path / "drive"), "road": "flat"}, 1.0)
    saved = []
    monkeypatch.setattr(matplotlib.figure.Figure, "savefig", lambda fig, path, **kw: saved.append((path, fig)))
    monkeypatch.setattr(plt, "close", lambda fig=None: None)
    plot_overlays(result, tmp_path, car="mycar.yaml")
    try:
        assert {p.name for p, _ in saved} == {"validate_damper_stroke.png", "validate_body_rates.png"}
        for path, fig in saved:
            assert_readable(fig, path.name)
            assert "mycar.yaml" in fig._suptitle.get_text()
            for ax in fig.axes:
                unit = UNIT.search(ax.get_ylabel()).group(0)[1:-1]
                assert unit in ("m", "rad/s") and "RMS err" in ax.get_title("right")
                assert ax.get_title("right").split(",")[0].endswith(unit)
    finally:
        monkeypatch.undo()
        plt.close("all")


def test_the_validation_table_names_the_unit_of_each_rms_error():
    from baja_sim.bag.validate import channel_metrics, report_rows

    t = np.linspace(0.0, 1.0, 101)
    m = {
        "damper_stroke_fl": channel_metrics(t, np.sin(t), 1.2 * np.sin(t)),
        "gyro_yaw_rate": channel_metrics(t, np.cos(t), np.cos(t)),
    }
    rows = report_rows(m)
    assert rows[0].split()[:2] == ["channel", "unit"]
    units = {r.split()[0]: r.split()[1] for r in rows[2:]}
    assert units == {"damper_stroke_fl": "m", "gyro_yaw_rate": "rad/s"}


@pytest.fixture
def saved_figures(monkeypatch):
    """Every figure a command saves, kept open instead of written."""
    saved = []
    monkeypatch.setattr(matplotlib.figure.Figure, "savefig", lambda fig, path, **kw: saved.append((str(path), fig)))
    monkeypatch.setattr(plt, "close", lambda fig=None: None)
    yield saved
    monkeypatch.undo()
    plt.close("all")


def test_the_quarter_car_plot_names_the_law(tmp_path, capsys, saved_figures):
    from baja_sim.cli.main import main

    argv = ["quarter-car", "--duration-s", "3", "--law", "skyhook", "--gain-nspm", "900", "--plot", str(tmp_path)]
    assert main(argv) == 0
    assert len(saved_figures) == 1
    fig = saved_figures[0][1]
    assert_readable(fig)
    assert "skyhook law, G 900 N s/m" in fig._suptitle.get_text()


def test_the_damper_plots_are_readable(tmp_path, saved_figures):
    from baja_sim.damper_lab.plots import make_plots

    make_plots(tmp_path, quick=True)
    assert saved_figures
    for path, fig in saved_figures:
        assert_readable(fig, path)
