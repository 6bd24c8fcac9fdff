"""Commands' text mode through the one formatter: the same figures as --json, read by a person."""

from __future__ import annotations

import json
import re

from baja_sim.cli.main import main

REPR = re.compile(r"[\[{]'|\[\d|\{\"")


def too_many_digits(text: str) -> list[str]:
    """The decimal numbers of ``text`` with more than four significant digits."""
    found = []
    for number in re.findall(r"(?<![\w.])-?\d+\.\d+(?![\d.]|e)", text):
        digits = number.lstrip("-").replace(".", "").lstrip("0")
        if len(digits) > 4:
            found.append(number)
    return found


def _run(capsys, *argv):
    rc = main(list(argv))
    cap = capsys.readouterr()
    assert rc == 0, cap.err
    return cap.out


def test_ride_text_names_the_law_the_car_the_settling_and_every_figure(capsys, tmp_path):
    text = _run(capsys, "ride", "--duration-s", "3", "--road", "flat")
    data = json.loads(_run(capsys, "ride", "--duration-s", "3", "--road", "flat", "--json"))
    lines = text.splitlines()
    assert lines[0] == "ride flat at 25 km/h, car vehicle.yaml: passive car (no controller, MR dampers off)"
    assert re.search(r"^duration_s\s+2 s  \(of the 3 s run, the first 1 s left out: the car settling\)$", text, re.M)
    assert data["duration_s"] == 2.0  # the JSON keeps its value; the text says why it is not 3
    for key in data:
        if key != "config":
            assert re.search(rf"^{key}\s", text, re.M), key
    assert re.search(r"^wheel_rms\s+FL \S+  FR \S+  RL \S+  RR \S+ m/s\^2$", text, re.M)
    assert re.search(r"^vdv_wb\s+\S+ m/s\^1\.75$", text, re.M)
    assert lines[-1].startswith("read ") and lines[-1].endswith("vehicle.yaml")
    assert not too_many_digits(text) and not REPR.search(text)


def test_ride_with_a_law_names_it_with_its_gain(capsys):
    text = _run(capsys, "ride", "--duration-s", "2", "--road", "flat", "--law", "skyhook", "--gain-nspm", "1200")
    assert text.splitlines()[0].endswith(": skyhook law, G 1200 N s/m, ideal damper, sensors estimator")
    assert re.search(r"^mean_current_a\s+FL \S+  FR \S+  RL \S+  RR \S+ A$", text, re.M)


def test_config_check_is_a_table(capsys):
    text = _run(capsys, "config", "check", "config/vehicle.yaml", "config/control.yaml")
    lines = text.splitlines()
    assert lines[0] == "checked:" and lines[1].split() == ["file", "node", "valid"]
    assert all(line.split()[-1] == "yes" for line in lines[2:])
    assert not REPR.search(text)


def test_config_show_keeps_its_range_column(capsys):
    text = _run(capsys, "config", "show", "vehicle_simulator")
    head = text.splitlines()[0].split()
    assert head == ["name", "value", "unit", "range", "source"]
    assert re.search(r"^passive_damper\.c_fac\s+1\.0\s+1\s+0 \.\. 1\s", text, re.M)


def test_damper_inverse_text_has_units_and_the_sign_it_assumed(capsys):
    text = _run(capsys, "damper", "inverse", "--velocity", "0.3", "--force", "1500")
    assert re.search(r"^velocity_mps\s+0\.3 m/s$", text, re.M)
    assert re.search(r"^current_a\s+\S+ A$", text, re.M) and re.search(r"^force_demand_n\s+1500 N$", text, re.M)
    assert "0 counts as positive" in text and not too_many_digits(text)


def test_graph_run_names_the_law_its_controller_ran(tmp_path):
    from baja_control.control.params import SystemControllerParams
    from baja_control.params import load_params
    from baja_control.params.paths import resolve_config
    from baja_sim.cli.graph_cmd import graph_law

    control = resolve_config("control.yaml")
    law = load_params(control, SystemControllerParams, "system_controller").law
    over = tmp_path / "over.yaml"
    over.write_text(
        "/system_controller:\n  ros__parameters:\n    law:\n      law: groundhook\n      gain_nspm: 777.0\n"
    )
    assert graph_law({"system_controller": [control]}).startswith(f"{law.law} law")
    assert graph_law({"control_stack": [control, over]}) == "groundhook law, G 777 N s/m"
    assert graph_law({"recorder": [control]}) is None
    assert graph_law({"system_controller": [tmp_path / "missing.yaml"]}) is None


def test_config_show_lists_a_list_value_exactly_without_brackets(capsys):
    from baja_sim.vehicle_params import VehicleParams

    text = _run(capsys, "config", "show", "vehicle_simulator")
    velocities = VehicleParams().passive_damper.velocities_mps
    row = next(line for line in text.splitlines() if line.startswith("passive_damper.velocities_mps "))
    assert ", ".join(str(v) for v in velocities) in row and "[" not in row.split("m/s")[0]
