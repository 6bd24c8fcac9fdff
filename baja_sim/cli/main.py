"""Entry point of the ``baja`` command.

Each sub-command lives in its own module that exposes ``register(subparsers)``;
that function adds its parser and sets ``func`` to a callable taking the parsed
arguments and returning an exit code. Modules import heavy dependencies inside
their run functions so ``baja --help`` stays fast.
"""

from __future__ import annotations

import importlib
import os
import sys
from collections.abc import Sequence

from baja_control import __version__
from baja_control.errors import BajaError, os_error_line
from baja_sim.cli.feedback import compile_notice, wants_notice
from baja_sim.cli.parser import BajaArgumentParser, leaf_parser

#: Modules providing sub-commands, in the order ``baja --help`` lists them.
COMMAND_MODULES: tuple[str, ...] = (
    "baja_sim.cli.config_cmd",
    "baja_sim.cli.identify_cmd",
    "baja_sim.cli.tyre_cmd",
    "baja_sim.cli.comfort_cmd",
    "baja_sim.cli.damper_cmd",
    "baja_sim.cli.ride_cmd",
    "baja_sim.cli.handling_cmd",
    "baja_sim.cli.quarter_car_cmd",
    "baja_sim.cli.graph_cmd",
    "baja_sim.cli.bag_cmd",
    "baja_sim.cli.replay_cmd",
    "baja_sim.cli.hil_cmd",
    "baja_sim.cli.car_cmd",
    "baja_sim.cli.sweep_cmd",
    "baja_sim.cli.report_cmd",
    "baja_sim.cli.calibrate_cmd",
    "baja_sim.cli.list_cmd",
    "baja_sim.cli.examples_cmd",
    "baja_sim.cli.completion_cmd",
)


#: Exit code of a command whose reader closed the pipe (128 + SIGPIPE), as a shell reports it.
EXIT_BROKEN_PIPE = 141


def build_parser() -> BajaArgumentParser:
    parser = BajaArgumentParser(
        prog="baja",
        description=(
            "Semi-active MR-damper suspension for a Baja car: simulate, fit damper models, "
            "evaluate ride and handling, run and replay the ROS 2 node graph."
        ),
    )
    parser.add_argument("--version", action="version", version=f"baja {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in COMMAND_MODULES:
        importlib.import_module(name).register(sub)
    return parser


def _quiet_broken_pipe() -> int:
    """End quietly when the reader of stdout went away (``baja config show | head``).

    Python would report the pipe again when it flushes stdout at exit, so stdout is
    pointed at /dev/null first; nothing more can reach the reader anyway.
    """
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError):
        pass
    return EXIT_BROKEN_PIPE


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args, extras = parser.parse_known_args(argv)
    leaf = leaf_parser(parser, args)
    if extras:
        if isinstance(leaf, BajaArgumentParser):
            leaf.unknown_arguments(extras)
        leaf.error(f"unrecognized arguments: {' '.join(extras)}")
    func = getattr(args, "func", None)
    if func is None:
        leaf.print_help()
        return 2
    # the full sub-command in every error line: "baja damper fit: error: ..."
    prefix = leaf.prog
    try:
        with compile_notice(wants_notice(args)):
            return int(func(args) or 0)
    except BrokenPipeError:
        return _quiet_broken_pipe()
    except BajaError as exc:
        print(f"{prefix}: error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:
        # the operating system refused: a full disk (ENOSPC, or EFBIG past a file size
        # limit), no permission (EACCES), a read-only file system (EROFS), ... One line
        # naming the path; the writers leave no partial output behind
        print(f"{prefix}: error: {os_error_line(exc)}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"{prefix}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
