"""Vectorised CDR of many messages of one fixed-size layout: the importer's encoder, the replay's decoder.

Messages of one topic in a bag usually all have the same byte length (constant frame_id,
fixed arrays), so every float64 field sits at the same offset in each. The offsets are
found by probing: one message is deserialised with the rosbags type store, each float64
leaf set to a unique sentinel, serialised again and the sentinels located. A block of N
messages is then an (N, L) byte matrix: decoding reads the columns, encoding overwrites
them in copies of the template (as the rosbags type store serialises it: the same values,
zero padding, where rclpy leaves padding bytes unset). Stamps: every baja sensor message
starts with std_msgs/Header (stamp sec int32 at byte 4, nanosec uint32 at byte 8, after the
4-byte CDR encapsulation header). A message that is not little-endian CDR, whose layout
changes with its values, or whose probe is ambiguous has no fixed layout (ValueError; the
decoder then returns None and the caller decodes message by message).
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


class FixedLayout:
    """Byte offsets of ``paths`` (float64 leaves, dotted; None: every leaf) in messages shaped like ``template``."""

    def __init__(self, template: bytes, msgtype: str, store: Any, paths: list[str] | None = None) -> None:
        if len(template) < 12 or template[1] != 1:  # CDR_LE encapsulation
            raise ValueError(f"{msgtype}: template is not little-endian CDR")
        probe = store.deserialize_cdr(bytes(template), msgtype)
        canonical = bytes(store.serialize_cdr(probe, msgtype))  # zero padding (rclpy leaves padding bytes unset)
        if len(canonical) != len(template):
            raise ValueError(f"{msgtype}: the type store serialises the template to another length")
        self.template = np.frombuffer(canonical, dtype=np.uint8)
        leaves = {p: (parent, attr, count) for p, parent, attr, count in _leaves(probe)}
        paths = list(leaves) if paths is None else paths
        missing = [p for p in paths if p not in leaves]
        if missing:
            raise ValueError(f"{msgtype}: no float64 leaves {missing}")
        patterns: dict[str, list[bytes]] = {}
        k = 0  # sentinels numbered across all leaves: each value occurs once
        for p in paths:
            parent, attr, count = leaves[p]
            vals = -(np.arange(k, k + max(count, 1), dtype=np.float64) + 1.0) * 1.2345678901e-299
            k += max(count, 1)
            setattr(parent, attr, float(vals[0]) if count < 0 else vals)
            patterns[p] = [struct.pack("<d", v) for v in vals]
        blob = bytes(store.serialize_cdr(probe, msgtype))
        if len(blob) != len(template):
            raise ValueError(f"{msgtype}: the layout changes with the values")
        #: path -> (byte offset, count; -1 for a scalar)
        self.offsets: dict[str, tuple[int, int]] = {}
        for p, pats in patterns.items():
            first = blob.find(pats[0])
            if (
                first < 0
                or blob.count(pats[0]) != 1
                or any(blob[first + 8 * i : first + 8 * i + 8] != pat for i, pat in enumerate(pats))
            ):
                raise ValueError(f"{msgtype}: leaf {p} not found once in the probe")
            self.offsets[p] = (first, leaves[p][2])

    def encode(self, stamps_ns: np.ndarray, values: dict[str, np.ndarray]) -> np.ndarray:
        """(N, L) uint8: one message per row; ``values[path]`` is (N,) or (N, count)."""
        n = int(stamps_ns.size)
        mat = np.tile(self.template, (n, 1))
        for p, (off, count) in self.offsets.items():
            m = max(count, 1)
            v = np.ascontiguousarray(np.asarray(values[p], dtype="<f8").reshape(n, m))
            mat[:, off : off + 8 * m] = v.view(np.uint8).reshape(n, 8 * m)
        sec = (stamps_ns // 1_000_000_000).astype("<i4")
        nsec = (stamps_ns % 1_000_000_000).astype("<u4")
        mat[:, 4:8] = sec.reshape(n, 1).view(np.uint8)
        mat[:, 8:12] = nsec.reshape(n, 1).view(np.uint8)
        return mat

    def decode(self, mat: np.ndarray) -> dict[str, np.ndarray]:
        """Path -> (N,) or (N, count) float64 array, plus ``stamp_ns`` (N,) int64, of the (N, L) messages."""
        out: dict[str, np.ndarray] = {}
        for p, (off, count) in self.offsets.items():
            arr = np.ascontiguousarray(mat[:, off : off + 8 * max(count, 1)]).view("<f8")
            out[p] = arr[:, 0] if count < 0 else arr
        sec = np.ascontiguousarray(mat[:, 4:8]).view("<i4")[:, 0].astype(np.int64)
        nsec = np.ascontiguousarray(mat[:, 8:12]).view("<u4")[:, 0].astype(np.int64)
        out["stamp_ns"] = sec * 1_000_000_000 + nsec
        return out


def decode_fixed(raws: list[bytes], msgtype: str, store: Any) -> dict[str, np.ndarray] | None:
    """:meth:`FixedLayout.decode` of every float64 leaf of ``raws``; None when they have no fixed layout."""
    if not raws or any(len(r) != len(raws[0]) for r in raws):
        return None
    try:
        layout = FixedLayout(raws[0], msgtype, store)
    except ValueError:
        return None
    return layout.decode(np.frombuffer(b"".join(raws), dtype=np.uint8).reshape(len(raws), len(raws[0])))
