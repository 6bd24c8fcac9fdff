"""The rehearsal's computer-clock hook (baja_sim.desk_graph.computer_clock): every value that
reaches the car processes' environment (the offset file's path and content, the library's
path) is checked; nothing it did not write is overwritten."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from baja_control.errors import ConfigError
from baja_sim.desk_graph import computer_clock as cc


@pytest.mark.parametrize("seconds", [-0.001, -2.0, math.nan, math.inf, cc.MAX_OFFSET_S + 1.0, "2"])
def test_an_offset_outside_0_to_a_day_is_refused(seconds) -> None:
    with pytest.raises(ConfigError, match="offset"):
        cc.offset_text(seconds)


def test_offsets_are_written_atomically_and_read_back(tmp_path: Path) -> None:
    f = tmp_path / "clock"
    cc.set_offset(f, 0.0)
    assert cc.read_offset(f) == 0.0
    cc.set_offset(f, -0.0)  # the zero a sum of steps may give: +0
    assert f.read_text() == "+0.000000\n"
    cc.set_offset(f, 2.06)
    assert f.read_text() == "+2.060000\n" and cc.read_offset(f) == pytest.approx(2.06)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["clock"]  # no temporary left


@pytest.mark.parametrize(
    "content", ["", "2", "-2", "+2 x1", "+2; touch pwned", "@2026-01-01 00:00:00", "+1e9", "+99999999", "+2\n+3"]
)
def test_a_foreign_or_hostile_offset_file_is_refused_and_kept(tmp_path: Path, content: str) -> None:
    f = tmp_path / "clock"
    f.write_text(content)
    with pytest.raises(ConfigError, match="computer clock"):
        cc.read_offset(f)
    with pytest.raises(ConfigError, match="computer clock"):
        cc.set_offset(f, 1.0)
    assert f.read_text() == content  # not overwritten


@pytest.mark.parametrize("name", ["a b", "a:b", "a$b", "a'b", 'a"b', "a%b", "a\nb", "a;b", "a`b"])
def test_a_path_that_could_split_or_expand_in_the_environment_is_refused(tmp_path: Path, name: str) -> None:
    d = tmp_path / name
    d.mkdir()
    f = d / "clock"
    cc.set_offset(f, 0.0)
    with pytest.raises(ConfigError, match="offset file"):
        cc.faketime_env(f)


def test_a_symlink_or_a_missing_file_is_refused(tmp_path: Path) -> None:
    target = tmp_path / "clock"
    cc.set_offset(target, 0.0)
    link = tmp_path / "link"
    link.symlink_to(target)
    for f in (link, tmp_path / "missing"):
        with pytest.raises(ConfigError, match="not a regular file"):
            cc.faketime_env(f)
    with pytest.raises(ConfigError, match="not a regular file"):
        cc.set_offset(link, 1.0)
    assert cc.read_offset(target) == 0.0


def test_the_environment_preloads_the_thread_safe_library_and_leaves_the_steady_clock(tmp_path: Path) -> None:
    f = tmp_path / "clock"
    cc.set_offset(f, 0.0)
    env = cc.faketime_env(f)
    assert env["LD_PRELOAD"].endswith("/libfaketimeMT.so.1") and Path(env["LD_PRELOAD"]).is_file()
    assert env["FAKETIME_TIMESTAMP_FILE"] == str(f)
    assert env["DONT_FAKE_MONOTONIC"] == "1" and env["FAKETIME_NO_CACHE"] == "1"
