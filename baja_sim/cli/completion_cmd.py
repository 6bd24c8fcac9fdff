"""``baja completion bash|zsh``: a shell completion script for every command, option and choice.

Generated from the parser itself (shtab), so it always matches the installed ``baja``.
Install: ``baja completion bash > ~/.local/share/bash-completion/completions/baja``, or
``baja completion zsh > "${fpath[1]}/_baja"``.
"""

from __future__ import annotations

import argparse
from typing import Any

from baja_sim.cli.output import add_quiet_flag

SHELLS = ("bash", "zsh")


def register(sub: Any) -> None:
    p = sub.add_parser("completion", help="print a bash or zsh completion script for baja")
    p.add_argument("shell", choices=SHELLS, help="the shell to complete in")
    add_quiet_flag(p)  # nothing to silence: the script is the result; accepted as on every command
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    import shtab

    from baja_sim.cli.main import build_parser

    print(shtab.complete(build_parser(), shell=args.shell), end="")
    return 0
