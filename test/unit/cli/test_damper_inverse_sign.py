"""``baja damper inverse`` says which coefficient set (acceleration sign) it used."""

from __future__ import annotations

import json

import pytest

from baja_control.damper import presets
from baja_sim.cli.main import main


def _inverse(capsys, *extra):
    assert main(["damper", "inverse", "--velocity-mps", "0.3", "--force-n", "600", "--json", *extra]) == 0
    return json.loads(capsys.readouterr().out)


@pytest.mark.parametrize(("acceleration", "sign"), [(None, "positive"), ("2.5", "positive"), ("-2.5", "negative")])
def test_the_named_set_is_the_one_whose_current_was_returned(capsys, acceleration, sign):
    out = _inverse(capsys, *(["--acceleration-mps2", acceleration] if acceleration else []))
    assert out["coefficient_set"].startswith(f"acceleration {sign} set")
    assert ("0 counts as positive" in out["coefficient_set"]) == (acceleration is None)
    model = presets.seed_polynomial_model()
    selector = float(acceleration or 0.0)
    # independent of the inverse: F = s_b + s_c I (eq. 20) at the chosen set, solved for I
    s_b = float(model.force(0.3, 0.0, selector))
    s_c = float(model.force(0.3, 1.0, selector)) - s_b
    assert out["unclamped_current_a"] == pytest.approx((600.0 - s_b) / s_c)
    assert out["current_a"] == pytest.approx(min(max((600.0 - s_b) / s_c, 0.0), 2.0))


def test_the_two_signs_give_different_sets_and_the_plain_table_has_one(capsys):
    pos = _inverse(capsys, "--acceleration-mps2", "1")
    neg = _inverse(capsys, "--acceleration-mps2", "-1")
    assert pos["unclamped_current_a"] != neg["unclamped_current_a"]
    assert _inverse(capsys, "--model", "polynomial_plain")["coefficient_set"] == "the one set (no split)"
