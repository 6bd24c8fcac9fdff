"""``baja completion``: the bash script completes commands, nested actions, options and choices."""

from __future__ import annotations

import shutil
import subprocess

import pytest

from baja_sim.cli.main import COMMAND_MODULES, main

BASH = shutil.which("bash")


def _script(shell, capsys):
    assert main(["completion", shell]) == 0
    return capsys.readouterr().out


def _complete(script_path, words):
    """COMPREPLY of the generated completion for the command line ``words`` (last = being typed)."""
    line = " ".join(words)
    program = (
        f"source {script_path}; COMP_WORDS=({line}); COMP_CWORD={len(words) - 1}; "
        f'COMP_LINE="{line}"; COMP_POINT={len(line)}; _shtab_baja; printf "%s\\n" "${{COMPREPLY[@]}}"'
    )
    out = subprocess.run([BASH, "-c", program], capture_output=True, text=True, timeout=60, check=True)
    return set(out.stdout.split())


@pytest.mark.skipif(BASH is None, reason="no bash on this machine")
def test_bash_completion_offers_commands_actions_options_and_choices(tmp_path, capsys):
    path = tmp_path / "baja.bash"
    path.write_text(_script("bash", capsys))
    assert _complete(path, ["baja", "ri"]) == {"ride"}
    assert len(_complete(path, ["baja", ""])) == len(COMMAND_MODULES)
    assert _complete(path, ["baja", "bag", "re"]) == {"recover"}
    assert "--speed-kmh" in _complete(path, ["baja", "ride", "--spe"])
    assert _complete(path, ["baja", "ride", "--law", "sky"]) == {"skyhook", "skyhook_2state"}
    # a former spelling (a hidden deprecated alias) is not offered
    offered = _complete(path, ["baja", "ride", "--"])
    assert "--vehicle" in offered and "--config" not in offered and "--duration" not in offered


def test_zsh_completion_names_every_command(capsys):
    script = _script("zsh", capsys)
    assert script.startswith("#compdef baja")
    for name in ("ride", "quarter-car", "completion", "list"):
        assert name in script
