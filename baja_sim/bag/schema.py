"""A bag's own message definitions against today's: the field layout must be the same.

A bag stores each message type's definition (MCAP Schema record, ``ros2msg`` text:
the type, then ``====`` and ``MSG: pkg/Type`` for each nested type). The readers
decode with today's definitions (baja_control.recording.typestore); a bag written with
another layout (a field float32 that is float64 today, a field added) would decode
into garbage, so :func:`check_layout` compares the flattened field lists first and
names the difference. Comments, constants and formatting do not count.
"""

from __future__ import annotations

from functools import lru_cache

from baja_control.errors import DataError

_SEP = "=" * 80 + "\n"


def _full(name: str) -> str:
    parts = name.strip().split("/")
    return f"{parts[0]}/msg/{parts[-1]}" if len(parts) == 2 else name.strip()


@lru_cache(maxsize=256)
def _parse(msgtype: str, encoding: str, text: str) -> dict:
    """Type name -> (constants, fields) as rosbags' type system gives them."""
    from rosbags.typesys import get_types_from_idl, get_types_from_msg

    if encoding == "ros2idl":
        return dict(get_types_from_idl(text))
    types: dict = {}
    parts = text.split(_SEP)
    types.update(get_types_from_msg(parts[0], msgtype))
    for part in parts[1:]:
        head, _, body = part.partition("\n")
        if not head.startswith("MSG: "):
            raise ValueError(f"nested definition without 'MSG:' header: {head[:60]!r}")
        types.update(get_types_from_msg(body, _full(head[5:])))
    return types


def _flatten(types: dict, name: str, prefix: str = "", depth: int = 0) -> list[tuple[str, str]]:
    """(field path, type) of every leaf, in order; nested messages expanded."""
    from rosbags.typesys.base import Nodetype

    if depth > 32:
        raise ValueError("nesting deeper than 32 levels")
    if name not in types:
        raise KeyError(name)
    out = []
    for fname, (kind, detail) in types[name][1]:
        path = f"{prefix}{fname}"
        if kind == Nodetype.BASE:
            out.append((path, _base(detail)))
        elif kind == Nodetype.NAME:
            out.extend(_flatten(types, detail, path + ".", depth + 1))
        else:  # array / sequence of a base or a named type
            (sub_kind, sub), count = detail
            suffix = f"[{count}]" if kind == Nodetype.ARRAY else (f"[<={count}]" if count else "[]")
            if sub_kind == Nodetype.BASE:
                out.append((path, _base(sub) + suffix))
            else:
                out.append((path, f"{sub}{suffix}"))
                out.extend((f"{path}[]{p[len('') :]}", t) for p, t in _flatten(types, sub, ".", depth + 1))
    return out


def _base(detail) -> str:
    name, bound = detail
    return f"{name}<={bound}" if bound else name


def layout(msgtype: str, encoding: str, text: str, fallback: dict | None = None) -> list[tuple[str, str]]:
    types = dict(fallback or {})
    types.update(_parse(msgtype, encoding, text))
    return _flatten(types, msgtype)


def today_layout(msgtype: str, store) -> list[tuple[str, str]]:
    return _flatten(store.fielddefs, msgtype)


def check_layout(bag, topic: str, msgtype: str, encoding: str, text: str, store) -> None:
    """DataError naming the bag, the topic and the first differing fields, unless the layouts agree."""
    if msgtype not in store.fielddefs:
        raise DataError(f"{bag}: topic {topic}: message type {msgtype} is unknown to the baja type store")
    if not text.strip():
        return  # a bag without definitions (e.g. SQLite3 of older distributions): nothing to compare
    try:
        theirs = layout(msgtype, encoding, text, store.fielddefs)
    except Exception as exc:
        raise DataError(
            f"{bag}: topic {topic}: the bag's definition of {msgtype} cannot be parsed "
            f"({type(exc).__name__}: {str(exc)[:120]})"
        ) from None
    ours = today_layout(msgtype, store)
    if theirs == ours:
        return
    a, b = dict(theirs), dict(ours)
    diffs = [f"{p} is {a[p]} in the bag, {b[p]} today" for p in a if p in b and a[p] != b[p]]
    diffs += [f"{p} ({a[p]}) only in the bag" for p in a if p not in b]
    diffs += [f"{p} ({b[p]}) missing from the bag" for p in b if p not in a]
    if not diffs:
        diffs = ["the fields are in another order"]
    shown = "; ".join(diffs[:4]) + (f" ... ({len(diffs)} differences)" if len(diffs) > 4 else "")
    raise DataError(
        f"{bag}: topic {topic}: the bag's {msgtype} has another layout than today's: {shown}; "
        f"it cannot be decoded with today's definition"
    )
