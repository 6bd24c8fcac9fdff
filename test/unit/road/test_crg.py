"""Measured Belgian block through pycrg: values, extension, malformed files."""

from __future__ import annotations

import numpy as np
import pytest

from baja_control.errors import FileFormatError
from baja_sim.road import DEFAULT_CRG_PATH, LEFT, RIGHT, belgian_block
from baja_sim.road.crg import mirror_extend

pytestmark = pytest.mark.skipif(not DEFAULT_CRG_PATH.exists(), reason="measured road not available")


@pytest.fixture(scope="module")
def raw():
    return belgian_block(None, detrend=False, fade_in_m=0.0)


def test_measured_size_and_elevation_are_sane(raw):
    # NOTICE.md: 10 m x 3.4 m, 1 cm grid; detrended track RMS about 21-23 mm, p-p about 90 mm
    assert raw.length_m == pytest.approx(10.0)
    assert raw.ds_m == 0.01 and raw.n_samples == 1001
    d = belgian_block(None, fade_in_m=0.0)
    for z in (d.z_left_m, d.z_right_m):
        assert 0.018 < z.std() < 0.026
        assert 0.06 < np.ptp(z) < 0.13
        assert abs(z.mean()) < 1e-12
    assert not np.allclose(d.z_left_m, d.z_right_m)  # two different tracks


def test_tracks_are_pycrg_values_at_plus_minus_half_track(raw):
    import pycrg

    with pycrg.DataSet.open(str(DEFAULT_CRG_PATH)) as ds:
        cp = ds.create_contact_point()
        u0 = ds.u_range()[0]
        for s in (0.0, 3.37, 9.99):
            assert raw.height(s, LEFT) == pytest.approx(cp.uv_to_z(u0 + s, 0.675), abs=1e-6)
            assert raw.height(s, RIGHT) == pytest.approx(cp.uv_to_z(u0 + s, -0.675), abs=1e-6)


def test_mirror_repeat_extension_is_continuous_and_symmetric():
    base = belgian_block(None, fade_in_m=0.0)
    long = belgian_block(47.0, fade_in_m=0.0, extension="mirror")
    assert long.length_m == pytest.approx(47.0)
    n = base.n_samples
    np.testing.assert_array_equal(long.z_left_m[:n], base.z_left_m)
    # z(2L - s) = z(s): the second 10 m are the first, backwards
    np.testing.assert_array_equal(long.z_left_m[n - 1 : 2 * n - 1], base.z_left_m[::-1])
    for zb, zl in ((base.z_left_m, long.z_left_m), (base.z_right_m, long.z_right_m)):
        assert np.abs(np.diff(zl)).max() <= np.abs(np.diff(zb)).max() + 1e-15  # no step at joints
    np.testing.assert_array_equal(mirror_extend(np.array([1.0, 2.0, 3.0]), 7), [1, 2, 3, 2, 1, 2, 3])


def test_lead_in_and_fade():
    r = belgian_block(30.0, lead_in_m=5.0, fade_in_m=1.0)
    assert r.length_m == pytest.approx(30.0)
    assert not r.z_left_m[:500].any()
    assert abs(r.height(5.0, LEFT)) < 1e-12
    assert np.abs(np.diff(r.z_left_m[495:700])).max() < 0.02


def test_malformed_crg_files(tmp_path):
    data = DEFAULT_CRG_PATH.read_bytes()
    trunc = tmp_path / "trunc.crg"
    trunc.write_bytes(data[:200000])
    junk = tmp_path / "junk.crg"
    junk.write_text("hello\nworld\n")
    for f in (trunc, junk):
        with pytest.raises(FileFormatError, match=f.name):
            belgian_block(path=f)
    with pytest.raises(FileFormatError, match="no such"):
        belgian_block(path=tmp_path / "none.crg")
    with pytest.raises(FileFormatError, match="does not contain the tracks"):
        belgian_block(path=DEFAULT_CRG_PATH, track_width_m=4.0)


def _raw_long_sections(path):
    """(v [m], u [m], z (n_u, n_v) [m]) read from the file itself, without pycrg: the OpenCRG
    header's v_right..v_left grid and the 'KRBI' block (big-endian float32 records, per u
    the reference-line heading then one value per long section, v_right first)."""
    data = path.read_bytes()
    head = data[: data.index(b"$KD_DEFINITION")].decode("latin-1")

    def value(key):
        line = next(ln for ln in head.splitlines() if ln.strip().startswith(key))
        return float(line.split("=")[1])

    v = np.arange(value("long_section_v_right"), value("long_section_v_left") + 1e-9, value("long_section_v_increment"))
    u = np.arange(
        value("reference_line_start_u"), value("reference_line_end_u") + 1e-9, value("reference_line_increment")
    )
    marker = b"$" * 72
    start = data.index(marker) + len(marker)
    while data[start : start + 1] in (b"\n", b"\r"):
        start += 1
    n = u.size * (v.size + 1)
    z = np.frombuffer(data[start : start + 4 * n], dtype=">f4").reshape(u.size, v.size + 1)[:, 1:]
    return v, u, z.astype(np.float64)


def test_left_track_is_the_files_positive_v_side(raw):
    """OpenCRG's v is positive to the left of the reference line (REP-103 y left): the left
    track must be the file's long sections at v = +0.675 m, independently of pycrg."""
    v, u, z = _raw_long_sections(DEFAULT_CRG_PATH)
    assert v[0] < 0 < v[-1] and u.size == raw.n_samples

    def at(v_m):
        return np.array([np.interp(v_m, v, row) for row in z])

    for track, v_m in ((LEFT, 0.675), (RIGHT, -0.675)):
        mine, file_side, other_side = raw.track(track), at(v_m), at(-v_m)
        ok = np.isfinite(file_side) & np.isfinite(other_side)
        assert ok.mean() > 0.9
        d = mine[ok] - file_side[ok]  # pycrg may shift z by a constant (its reference height)
        assert np.std(d) < 1e-9
        assert np.std(mine[ok] - other_side[ok]) > 0.01  # and not the mirrored side (40 mm apart)
