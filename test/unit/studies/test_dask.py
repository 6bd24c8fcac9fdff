"""The same sweep on a Dask LocalCluster (2 worker processes, loopback only) equals the local run."""

import pytest

pytest.importorskip("distributed")

from baja_sim.studies.runner import run_sweep
from baja_sim.studies.sweep import SweepSpec


@pytest.mark.timeout(300)
def test_dask_local_cluster_equals_local(tmp_path):
    spec = SweepSpec("ride", "skyhook", (0.0, 1500.0), (0.0, 0.5), duration_s=1.2)
    local = run_sweep(spec, tmp_path / "local", progress=False, batch_size=2)
    dask = run_sweep(spec, tmp_path / "dask", executor="dask", workers=2, progress=False, batch_size=1)
    assert [r["key"] for r in dask] == [r["key"] for r in local]
    for a, b in zip(local, dask):
        assert a["weighted_rms_wb"] == b["weighted_rms_wb"]
        assert a["wheel_rms_lp20hz"] == b["wheel_rms_lp20hz"]
    assert len({r["weighted_rms_wb"] for r in dask}) == 4
