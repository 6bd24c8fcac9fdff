import numpy as np
import pytest

from baja_control.damper import presets as P
from baja_control.errors import ConfigError


def hand_poly(coeffs, v):
    """Independent evaluation sum_i a_i v^i by an explicit loop."""
    total = 0.0
    for i, a in enumerate(coeffs):
        total += a * v**i
    return total


V_PEAK = 2 * np.pi * 2.0 * 0.030  # 30 mm amplitude, 2 Hz


@pytest.mark.parametrize("v,i", [(0.05, 0.0), (0.15, 1.0), (-0.2, 1.75), (0.3, 0.5)])
def test_table_3_14_golden_values(v, i):
    """Eq. 20 with the printed Table 3-14 coefficients, summed by hand."""
    m = P.seed_polynomial_model()
    bp = [-117.85, 4315.6, -222.42, -69.371e3, 9960.6, 637.92e3, -82.360e3, -1.8565e6, 160.92e3]
    cp = [-326.63, 9308.9, -14.651e3, -161.68e3, -278.95e3, 1.4131e6, 2.1054e6, -4.0640e6, -5.4088e6]
    bn = [-116.07, 3455.7, -2344.5, -42.468e3, 56.155e3, 363.02e3, -520.22e3, -1.0018e6, 1.5178e6]
    cn = [365.55, 8962.3, 15.878e3, -147.56e3, 305.33e3, 1.2800e6, -2.5316e6, -3.6935e6, 7.1070e6]
    assert m.force(v, i, +1.0) == pytest.approx(hand_poly(bp, v) + i * hand_poly(cp, v), rel=1e-12)
    assert m.force(v, i, -1.0) == pytest.approx(hand_poly(bn, v) + i * hand_poly(cn, v), rel=1e-12)


def test_table_3_14_lower_loop_is_positive_acceleration():
    """Resolution check: at v = 0 the positive-acceleration set lies below (Ch. 2.6.3.2.1)."""
    m = P.seed_polynomial_model()
    assert m.force(0.0, 1.0, 1.0) == pytest.approx(-117.85 - 326.63)
    assert m.force(0.0, 1.0, 1.0) < m.force(0.0, 1.0, -1.0)


def test_table_3_12_golden_value():
    m = P.polynomial_table_3_12().models[P.ALL_CURRENTS]
    b = [-129.82, 4299.9, -1023.5, -76.311e3, 15.682e3, 750.52e3, -62.226e3, -2.4073e6]
    c = [-66.87, 9487.3, 2157.2, -148.1e3, -21.256e3, 1.231e6, 67.164e3, -3.6607e6]
    assert m.force(0.25, 1.25) == pytest.approx(hand_poly(b, 0.25) + 1.25 * hand_poly(c, 0.25), rel=1e-12)


def test_table_3_13_missing_value_is_not_invented():
    with pytest.raises(ConfigError, match="c_3 of the negative-displacement set is missing"):
        P.polynomial_table_3_13()
    m = P.polynomial_table_3_13(c3_negative=-150e3).models[P.ALL_CURRENTS]
    assert m.c_neg[3] == -150e3 and m.c_neg[4] == -1.2177e6


def _sin_peak(model_force):
    t = np.arange(0, 2.0, 0.0005)
    x, v = 0.03 * np.sin(4 * np.pi * t), 0.03 * 4 * np.pi * np.cos(4 * np.pi * t)
    return np.max(np.abs(model_force(t, x, v)[len(t) // 2 :]))


@pytest.mark.parametrize("current", [0.5, 1.75])
def test_column_orders_reproduce_fmax_on_the_sinusoid(current):
    """F_max = RMS/NRMS (eq. 35) is reproduced by the resolved column orders within 4 %."""
    bw = P.bouc_wen_preset("table_3_6")
    kw = P.kwok_table_3_9()
    mb = P.modified_bingham_table_3_3()
    cases = [
        (bw, lambda t, x, v: bw.models[current].simulate(t, x, v, current)[0], 0.02),
        (kw, lambda t, x, v: kw.models[current].force(x, v), 0.02),
        (mb, lambda t, x, v: mb.models[current].simulate(t, v), 0.04),
    ]
    for preset, f, tol in cases:
        fmax = preset.errors["sinusoid"][current].implied_fmax_n
        assert _sin_peak(f) == pytest.approx(fmax, rel=tol), preset.name


def test_wrong_bouc_wen_order_would_fail_the_check():
    """The naive order (A, beta, gamma, n in cols 4-7) misses F_max badly: the check discriminates."""
    _, rows = P.bouc_wen_seed_rows("table_3_6")
    r = rows[0]
    naive = np.array([[r[0] * 1e3, r[1] * 1e3, r[2], r[3] * 1e3, r[4] * 1e3, r[5] * 1e3, r[6], r[7]]])
    from baja_control.damper import kernels as K

    peak = _sin_peak(lambda t, x, v: K.bw_simulate(x, v, np.zeros_like(x), 0.0005, np.array([0.5]), naive, 0.0)[0])
    assert abs(peak - P.bouc_wen_preset("table_3_6").errors["sinusoid"][0.5].implied_fmax_n) > 300


def test_si_conversion_matches_a_simulation_in_seed_units():
    """Eq. 10-11 integrated in mm, mm/s with the seed's numbers (fine explicit RK4, written here,
    velocity held over each 2 ms sample like the kernel) equals the SI kernel at 500 Hz."""
    _, rows = P.bouc_wen_seed_rows("table_3_7")
    c, k, al, g, b, n, A, f0 = rows[5]  # 1.25 A
    h = 2e-5
    t = np.arange(0, 0.6, h)
    th = np.floor(t / 0.002 + 1e-9) * 0.002  # sample-and-hold instants
    xm, vm = 30 * np.sin(4 * np.pi * th), 30 * 4 * np.pi * np.cos(4 * np.pi * th)

    def zd(z, v):
        return -g * z * abs(v) * abs(z) ** (n - 1) - b * v * abs(z) ** n + A * v

    z, fm = 0.0, np.empty(t.size)
    for j in range(t.size):
        fm[j] = k * xm[j] + c * vm[j] + al * z + f0
        v0 = vm[j]
        k1 = zd(z, v0)
        k2 = zd(z + h / 2 * k1, v0)
        k3 = zd(z + h / 2 * k2, v0)
        k4 = zd(z + h * k3, v0)
        z += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    m = P.bouc_wen_model("table_3_7")
    ts = np.arange(0, 0.6, 0.002)
    fs, _ = m.simulate(ts, 0.03 * np.sin(4 * np.pi * ts), 0.03 * 4 * np.pi * np.cos(4 * np.pi * ts), 1.25)
    ref = fm[::100][: ts.size]
    assert np.max(np.abs(fs - ref)) < 0.005 * np.max(np.abs(ref))


def test_table_3_7_implies_consistent_random_peak_velocity():
    """With the resolved order every current >= 0.25 A implies a Random #1 peak velocity of
    0.33-0.40 m/s (negative peak: c v + alpha z_max - F0 = F_max)."""
    levels, rows = P.bouc_wen_seed_rows("table_3_7")
    errs = P.bouc_wen_preset("table_3_7").errors["random1"]
    for i, r in zip(levels[1:], rows[1:]):
        c, _k, al, g, b, n, A, f0 = r
        zmax = (A / (b + g)) ** (1 / n)
        v = (errs[i].implied_fmax_n - al * zmax + f0) / (c * 1e3)
        assert 0.33 < v < 0.40, (i, v)


def test_off_state_constants_come_out_of_the_documented_fit():
    from baja_sim.damper_lab.study import fit_off_state

    res = fit_off_state()
    for k, v in P.OFF_STATE_KWOK_FITTED.items():
        assert res.parameters[k] == pytest.approx(v, rel=1e-3, abs=1e-3), k


def test_all_presets_build_and_carry_a_resolution_note():
    for name, build in P.PRESETS.items():
        p = build()
        assert p.models and p.resolution, name
