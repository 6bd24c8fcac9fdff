"""`baja tyre` in-process: JSON keys, values equal to the model, errors."""

from __future__ import annotations

import json
import math

import pytest

from baja_sim.cli.main import main
from baja_sim.tyre import load_tir
from baja_sim.tyre.pac89 import pac89_forces


def _run(capsys, *argv):
    rc = main(["tyre", *argv, "--json"])
    out = capsys.readouterr()
    return rc, out


def test_json_keys_and_values(capsys):
    rc, out = _run(capsys, "--fz-n", "735.8", "--slip-angle-deg", "4", "--slip-ratio", "0.05", "--camber-deg", "1")
    assert rc == 0
    data = json.loads(out.out)
    co = load_tir().coefficient_array()
    fx, fy, mz = pac89_forces(co, 735.8, 0.05, math.radians(4.0), math.radians(1.0))
    assert data["fx_n"] == pytest.approx(float(fx))
    assert data["fy_n"] == pytest.approx(float(fy))
    assert data["mz_nm"] == pytest.approx(float(mz))
    assert data["fy_n"] > 0 and data["fx_n"] > 0


def test_pure_flag_and_lift_off(capsys):
    rc, out = _run(capsys, "--fz-n", "1000", "--slip-angle-deg", "0", "--slip-ratio", "0.1", "--pure")
    co = load_tir().coefficient_array(combined=False)
    assert json.loads(out.out)["fx_n"] == pytest.approx(float(pac89_forces(co, 1000.0, 0.1, 0.0)[0]))
    rc, out = _run(capsys, "--fz-n", "-5", "--slip-angle-deg", "5")
    data = json.loads(out.out)
    assert rc == 0 and data["fx_n"] == data["fy_n"] == data["mz_nm"] == 0.0


def test_bad_tir_file_is_a_clear_error(capsys, tmp_path):
    bad = tmp_path / "x.tir"
    bad.write_text("[MDI_HEADER]\nFILE_TYPE = 'tir'\n")
    rc, out = _run(capsys, "--fz-n", "700", "--slip-angle-deg", "2", "--tir", str(bad))
    assert rc == 2
    assert "x.tir" in out.err and "missing section" in out.err
