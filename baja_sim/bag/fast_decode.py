"""Vectorised decoding of many CDR messages of one fixed-size layout (speed for long bags).

Messages of one topic in a bag usually all have the same byte length (constant
frame_id, fixed arrays), so every float64 field sits at the same offset in each.
The offsets are found by probing: the first message is deserialised with the
rosbags type store, every float64 leaf set to a unique sentinel, serialised again
and the sentinels located; then all messages are read at once as an (N, L) byte
matrix. When the lengths differ, the byte order is not little-endian, or a probe is
ambiguous, :func:`decode_fixed` returns None and the caller decodes message by message.
Stamps: every baja sensor message starts with std_msgs/Header (stamp sec int32 at
byte 4, nanosec uint32 at byte 8, after the 4-byte CDR encapsulation header).
"""

from __future__ import annotations

import struct
from dataclasses import fields, is_dataclass
from typing import Any

import numpy as np


def _leaves(msg: Any, prefix: str = "") -> list[tuple[str, Any, str, int]]:
    """(path, parent, attribute, count) of every float64 leaf (float: count -1, or a non-empty array)."""
    out = []
    for f in fields(msg):
        value = getattr(msg, f.name)
        path = f"{prefix}{f.name}"
        if isinstance(value, float):
            out.append((path, msg, f.name, -1))  # -1: a scalar
        elif isinstance(value, np.ndarray) and value.dtype == np.float64 and value.size:
            out.append((path, msg, f.name, int(value.size)))
        elif is_dataclass(value) and f.name != "header":
            out.extend(_leaves(value, path + "."))
    return out


def decode_fixed(raws: list[bytes], msgtype: str, store) -> dict[str, np.ndarray] | None:
    """Field path -> (N,) or (N, count) float64 array, plus ``stamp_ns`` (N,) int64; None if not fixed."""
    if not raws:
        return None
    length = len(raws[0])
    if any(len(r) != length for r in raws) or raws[0][1] != 1:  # CDR_LE encapsulation
        return None
    probe = store.deserialize_cdr(raws[0], msgtype)
    leaves = _leaves(probe)
    k = 0
    sentinels: dict[str, list[bytes]] = {}
    for path, parent, attr, count in leaves:
        vals = -(np.arange(k, k + max(count, 1), dtype=np.float64) + 1.0) * 1.2345678901e-299
        k += max(count, 1)
        setattr(parent, attr, float(vals[0]) if count < 0 else vals)
        sentinels[path] = [struct.pack("<d", v) for v in vals]
    blob = bytes(store.serialize_cdr(probe, msgtype))
    if len(blob) != length:
        return None
    offsets: dict[str, tuple[int, int]] = {}
    for path, pats in sentinels.items():
        first = blob.find(pats[0])
        if first < 0 or blob.count(pats[0]) != 1:
            return None
        if any(blob[first + 8 * i : first + 8 * i + 8] != p for i, p in enumerate(pats)):
            return None
        count = next(c for pth, _p, _a, c in leaves if pth == path)
        offsets[path] = (first, count)
    mat = np.frombuffer(b"".join(raws), dtype=np.uint8).reshape(len(raws), length)
    out: dict[str, np.ndarray] = {}
    for path, (off, count) in offsets.items():
        n = max(count, 1)
        arr = np.ascontiguousarray(mat[:, off : off + 8 * n]).view("<f8")
        out[path] = arr[:, 0] if count < 0 else arr
    sec = np.ascontiguousarray(mat[:, 4:8]).view("<i4")[:, 0].astype(np.int64)
    nsec = np.ascontiguousarray(mat[:, 8:12]).view("<u4")[:, 0].astype(np.int64)
    out["stamp_ns"] = sec * 1_000_000_000 + nsec
    return out
