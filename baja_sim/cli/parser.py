"""The ``baja`` argument parser: whole option names only, and a hint on a typo.

argparse's default accepts any unambiguous prefix of an option (``--speed`` for
``--speed-kmh``), so a command line that works today breaks silently the day a
second option shares the prefix. Here every option is spelt out in full, and an
unknown option or choice gets the nearest valid spelling, as ``git`` does.

A renamed option keeps its former spelling for one release as a hidden alias
(:func:`deprecated_aliases`): it works as the new one does and prints a one-line notice
on stderr (``baja ride: --config is deprecated, use --vehicle``).
"""

from __future__ import annotations

import argparse
import difflib
import re
import sys
from collections.abc import Callable, Mapping, Sequence
from typing import Any, NoReturn

#: argparse's wording of a bad choice: ``invalid choice: 'rid' (choose from 'ride', 'sweep')``
_INVALID_CHOICE = re.compile(r"invalid choice: '(?P<value>[^']*)' \(choose from (?P<choices>.*)\)$")


def _closest(word: str, candidates: list[str]) -> str | None:
    """The candidate nearest to ``word`` (difflib ratio >= 0.6), or None."""
    matches = difflib.get_close_matches(word, candidates, n=1, cutoff=0.6)
    return matches[0] if matches else None


def _choice_hint(message: str) -> str:
    """`` (did you mean 'ride'?)`` for an invalid choice close to a valid one, else ``""``."""
    m = _INVALID_CHOICE.search(message)
    if m is None:
        return ""
    choices = [c.strip().strip("'") for c in m.group("choices").split(",")]
    best = _closest(m.group("value"), choices)
    return f"; did you mean '{best}'?" if best else ""


class BajaArgumentParser(argparse.ArgumentParser):
    """ArgumentParser without prefix matching whose errors suggest the nearest spelling.

    Sub-command parsers inherit the class (``add_subparsers`` uses the parent's type),
    so one instance at the top gives every ``baja`` command the same behaviour.
    """

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        kwargs.setdefault("allow_abbrev", False)
        super().__init__(*args, **kwargs)

    def option_names(self) -> list[str]:
        """Every option string this parser offers (``--vehicle``, ``-h``, ...); hidden
        deprecated aliases are accepted but never suggested."""
        return sorted(o for o, a in self._option_string_actions.items() if not isinstance(a, DeprecatedAlias))

    def parse_known_args(self, args: Any = None, namespace: Any = None) -> Any:
        ns, extras = super().parse_known_args(args, namespace)
        # a required option that has a deprecated alias is required here (argparse would count
        # only the new spelling as seen): either spelling sets it
        missing = [a for a in getattr(self, "_required_with_alias", []) if getattr(ns, a.dest, None) is None]
        if missing:
            self.error(
                "the following arguments are required: " + ", ".join("/".join(a.option_strings) for a in missing)
            )
        return ns, extras

    def nearest_option(self, name: str) -> str | None:
        """The option ``name`` was meant to be: the one it abbreviates, else the closest spelling."""
        options = self.option_names()
        longer = [o for o in options if o.startswith(name) and name.startswith("--")]
        if len(longer) == 1:
            return longer[0]
        return _closest(name, options)

    def unknown_arguments(self, extras: list[str]) -> NoReturn:
        """Exit with argparse's usage error for ``extras``, naming the nearest option of each."""
        pairs = []
        for token in extras:
            if token.startswith("-") and len(token) > 1:
                name = token.split("=", 1)[0]
                best = self.nearest_option(name)
                if best is not None:
                    pairs.append((name, best))
        if len(pairs) == 1:
            hint = f"; did you mean {pairs[0][1]}?"
        elif pairs:
            hint = "; did you mean " + ", ".join(f"{best} (for {name})" for name, best in pairs) + "?"
        else:
            hint = ""
        self.error(f"unrecognized arguments: {' '.join(extras)}{hint}")

    def error(self, message: str) -> NoReturn:
        super().error(message + _choice_hint(message))


def leaf_parser(parser: argparse.ArgumentParser, args: argparse.Namespace) -> argparse.ArgumentParser:
    """The innermost sub-command parser that ``args`` selected (``baja damper fit`` -> its parser)."""
    current = parser
    while True:
        subactions = [a for a in current._actions if isinstance(a, argparse._SubParsersAction)]
        if not subactions:
            return current
        action = subactions[0]
        name = getattr(args, action.dest, None) if action.dest != argparse.SUPPRESS else None
        if name is None or name not in action.choices:
            return current
        current = action.choices[name]


class DeprecatedAlias(argparse.Action):
    """A former spelling of ``target``: same values, a one-line notice on stderr, then the
    target's own action (so ``append``, ``store_true`` and choices behave as the new name)."""

    def __init__(
        self,
        option_strings: Sequence[str],
        dest: str,
        target: argparse.Action,
        prog: str,
        convert: Callable[[Any], Any] | None = None,
        note: str | None = None,
        **kwargs: Any,
    ) -> None:
        kwargs.pop("help", None)
        super().__init__(
            option_strings,
            dest,
            nargs=target.nargs,
            type=target.type,  # type: ignore[arg-type]
            choices=target.choices,
            metavar=target.metavar,
            help=argparse.SUPPRESS,
            **kwargs,
        )
        self.target, self.prog, self.convert, self.note = target, prog, convert, note

    def __call__(self, parser: Any, namespace: Any, values: Any, option_string: str | None = None) -> None:
        new = self.target.option_strings[0]
        extra = f" ({self.note})" if self.note else ""
        print(f"{self.prog}: {option_string} is deprecated, use {new}{extra}", file=sys.stderr)
        if self.convert is not None:
            values = self.convert(values)
        self.target(parser, namespace, values, new)


def deprecated_aliases(
    parser: argparse.ArgumentParser,
    renamed: Mapping[str, str],
    convert: Mapping[str, Callable[[Any], Any]] | None = None,
    notes: Mapping[str, str] | None = None,
) -> None:
    """Accept each ``old -> new`` of ``renamed`` as a hidden alias of ``parser``'s option ``new``
    for one release. ``convert[old]`` maps the old option's value to the new one's (another
    unit); ``notes[old]`` is added to the notice."""
    convert, notes = convert or {}, notes or {}
    for old, new in renamed.items():
        target = parser._option_string_actions[new]
        parser.add_argument(
            old, dest=target.dest, action=DeprecatedAlias, target=target, prog=parser.prog,
            convert=convert.get(old), note=notes.get(old),
        )  # fmt: skip
        if target.required:
            target.required = False
            target.help = f"{target.help} (required)" if target.help else "(required)"
            required = parser.__dict__.setdefault("_required_with_alias", [])
            if target not in required:
                required.append(target)


class RetiredFlag(argparse.Action):
    """A former flag whose behaviour is now the default: accepted, does nothing, and says so."""

    def __init__(self, option_strings: Sequence[str], dest: str, prog: str, note: str, **kwargs: Any) -> None:
        kwargs.pop("help", None)
        super().__init__(option_strings, argparse.SUPPRESS, nargs=0, help=argparse.SUPPRESS, **kwargs)
        self.prog, self.note = prog, note

    def __call__(self, parser: Any, namespace: Any, values: Any, option_string: str | None = None) -> None:
        print(f"{self.prog}: {option_string} is deprecated, {self.note}", file=sys.stderr)


def retired_flag(parser: argparse.ArgumentParser, flag: str, note: str) -> None:
    """Accept ``flag`` for one release as a no-op with a notice (``note``: what does its job now)."""
    parser.add_argument(flag, action=RetiredFlag, prog=parser.prog, note=note, default=argparse.SUPPRESS)


def refuse_ignored(args: argparse.Namespace, options: Mapping[str, str], why: str) -> None:
    """ConfigError naming the first of ``options`` (dest -> option string) that was given
    (not None) although the run would ignore it, and ``why``."""
    from baja_control.errors import ConfigError

    for dest, option in options.items():
        value = getattr(args, dest, None)
        if value is not None:
            raise ConfigError(f"{option} {value}: not used ({why}); expected it left out")
