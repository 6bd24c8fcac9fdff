import numpy as np
import pytest

from baja_control.damper import io
from baja_control.errors import FileFormatError
from baja_sim.damper_lab import excitation
from baja_sim.damper_lab.reference_damper import SYNTHETIC_LABEL, ReferenceDamper


def test_table_3_1_program():
    sets = excitation.TABLE_3_1
    assert len(sets) == 46 and [s.index for s in sets] == list(range(1, 47))
    s19 = sets[18]
    assert (s19.stroke_mm, s19.frequency_hz) == (30.0, 2.0)
    assert {0.0, 0.25, 0.5, 0.75, 1.25, 1.75} <= set(s19.currents_a)  # the Ch. 3.2.4 currents
    assert all(max(s.currents_a) <= 2.0 for s in sets)
    assert sets[44].name == "random1" and sets[45].frequency_hz is None
    assert max(s.frequency_hz for s in sets[:44]) == 20.0 and min(s.frequency_hz for s in sets[:44]) == 0.1


def test_random_signals_are_bounded_distinct_and_consistent():
    t, x1, v1 = excitation.random_displacement("random1", 8.0)
    _, x2, _v2 = excitation.random_displacement("random2", 8.0)
    assert np.max(np.abs(v1)) == pytest.approx(0.37) and np.max(np.abs(x1)) <= 0.030
    assert np.corrcoef(x1, x2)[0, 1] < 0.3
    np.testing.assert_allclose(np.gradient(x1, t), v1, atol=1e-12)
    spec = np.abs(np.fft.rfft(v1)) ** 2
    f = np.fft.rfftfreq(t.size, t[1] - t[0])
    band = (f >= 1.0) & (f <= 15.0)
    assert spec[band].sum() > 0.8 * spec.sum()  # velocity content in the stated band


def test_reference_damper_current_sags_as_it_heats():
    d = ReferenceDamper(seed=5)
    t, x, v = excitation.random_displacement("random1", 6.0)
    r = d.run(t, x, v, 1.5)
    assert r.temperature_c[-1] > r.temperature_c[0]
    first, last = r.current_a[:200].mean(), r.current_a[-200:].mean()
    assert last < first
    # I = V/R with V set cold: the ratio of currents is the inverse ratio of resistances
    ratio = d.resistance(r.temperature_c[:200].mean()) / d.resistance(r.temperature_c[-200:].mean())
    assert last / first == pytest.approx(ratio, rel=5e-3)
    assert np.std(r.force_n - r.true_force_n) == pytest.approx(5.0, rel=0.1)
    assert "SYNTHETIC" in r.label


def test_supply_limits_current_when_hot():
    d = ReferenceDamper(seed=5, temperature_c=71.0)
    t, x, v = excitation.sinusoid(0.01, 1.0, 0.2)
    r = d.run(t, x, v, 2.0)
    assert r.current_a.mean() == pytest.approx(2.0 * 5.0 / 7.0, rel=2e-2)  # V = 10 V, R = 7 ohm


def test_csv_round_trip_and_header(tmp_path):
    p = tmp_path / "d.csv"
    t = np.arange(5) * 0.002
    io.write_csv(p, t, t * 2, t * 0 + 1, t * 3, comment=SYNTHETIC_LABEL)
    text = p.read_text()
    assert text.startswith("# SYNTHETIC")
    d = io.read_csv(p)
    np.testing.assert_allclose(d["displacement_m"], t * 2)
    bad = tmp_path / "bad.csv"
    bad.write_text("t,x,i,f\n0,0,0,0\n")
    with pytest.raises(FileFormatError, match="expected 'time_s,displacement_m,current_a,force_n'"):
        io.read_csv(bad)
    with pytest.raises(FileFormatError, match="no such file"):
        io.read_csv(tmp_path / "none.csv")
