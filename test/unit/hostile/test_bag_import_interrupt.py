"""An interrupted ``bag import`` leaves nothing that looks like a whole bag."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import pytest

from ._bag_hostile import REPO, SEED_MAP, csv_text


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM, signal.SIGHUP], ids=lambda s: s.name)
def test_a_stop_signal_during_import_leaves_no_bag(tmp_path, sig):
    """Ctrl-C, a kill and a closed terminal alike: the partial bag folder is removed."""
    csv = tmp_path / "long.csv"
    csv.write_text(csv_text(rows=300_000))  # several seconds of writing even on a quiet machine
    out = tmp_path / "bag"
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "baja_sim.cli.main",
            "bag",
            "import",
            str(csv),
            "--channels",
            str(SEED_MAP),
            "--out",
            str(out),
        ],
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        # a test runner started in the background inherits SIGINT ignored:
        # the import must see Ctrl-C as a terminal would deliver it
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    try:
        deadline = time.monotonic() + 120
        # wait until messages are being written (an .mcap somewhere under tmp_path with data)
        while time.monotonic() < deadline and proc.poll() is None:
            files = [p for p in tmp_path.rglob("*.mcap") if p.stat().st_size > 100_000]
            if files:
                break
            time.sleep(0.05)
        assert proc.poll() is None, f"import finished before the interrupt: {proc.communicate()}"
        proc.send_signal(sig)
        _out, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == 130, err
    assert not out.exists(), f"an interrupted import left {sorted(p.name for p in out.iterdir())}"
    assert not list(tmp_path.rglob("metadata.yaml"))  # nothing anywhere looks whole
    assert sorted(p.name for p in tmp_path.iterdir()) == ["long.csv"]  # no hidden partial folder either
    assert len(err.strip().splitlines()) == 1  # 'interrupted', no traceback
