"""The README's Python API example runs as written (so it cannot rot) and says what the
single runs and the sweep compute."""

from __future__ import annotations

import contextlib
import io
import re
from pathlib import Path

import pytest

README = Path(__file__).resolve().parents[2] / "README.md"


def _example() -> str:
    text = README.read_text(encoding="utf-8")
    section = text.split("## Python API", 1)[1].split("\n## ", 1)[0]
    blocks = re.findall(r"```python\n(.*?)```", section, flags=re.DOTALL)
    assert len(blocks) == 1, "the Python API section has one python example"
    return blocks[0]


@pytest.fixture(scope="module")
def ran() -> tuple[dict, str]:
    names: dict = {}
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(_example(), str(README), "exec"), names)
    return names, out.getvalue()


def test_the_example_runs_and_prints(ran):
    _, printed = ran
    lines = printed.strip().splitlines()
    assert lines[0].startswith("Wb ") and "peak roll" in lines[1] and len(lines) == 4


def test_the_controlled_run_differs_from_the_passive_one_and_the_sweep_repeats_it(ran):
    names, _ = ran
    ride, passive, recs = names["ride"], names["passive"], names["rec"]
    assert ride.summary["weighted_rms_wb"] != passive.summary["weighted_rms_wb"]
    assert ride.summary["control"] == "skyhook" and ride.summary["gain_nspm"] == 1200.0
    assert "control" not in passive.summary and passive.summary["c_fac"] == 0.2
    # the last sweep record (G = 1200 at 20 %) is the single skyhook run above (batched kernel vs closed loop)
    assert recs["gain_nspm"] == 1200.0 and recs["c_fac"] == 0.2
    assert recs["weighted_rms_wb"] == pytest.approx(ride.summary["weighted_rms_wb"], rel=1e-7)
