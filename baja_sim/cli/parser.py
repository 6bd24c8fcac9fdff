"""The ``baja`` argument parser: whole option names only, and a hint on a typo.

argparse's default accepts any unambiguous prefix of an option (``--speed`` for
``--speed-kmh``), so a command line that works today breaks silently the day a
second option shares the prefix. Here every option is spelt out in full, and an
unknown option or choice gets the nearest valid spelling, as ``git`` does.
"""

from __future__ import annotations

import argparse
import difflib
import re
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
        """Every option string this parser accepts (``--vehicle``, ``-h``, ...)."""
        return sorted(self._option_string_actions)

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
