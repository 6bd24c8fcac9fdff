"""Vectorised CDR encoding of many messages of one fixed-size layout (the importer's hot loop).

The inverse of :mod:`baja_sim.bag.fast_decode`: one template message (serialised by
whoever serialises it normally: rclpy for the sensor topics) is probed for the byte
offsets of the float64 leaves the caller fills (each set to a unique sentinel and
serialised again with the rosbags type store); a block of N messages is then an (N, L)
copy of the template (as the rosbags type store serialises it: the same values, zero
padding, where rclpy leaves padding bytes unset) with those columns and the header
stamp (sec int32 at byte 4, nanosec uint32 at byte 8) overwritten.
"""

from __future__ import annotations

import struct
from typing import Any

import numpy as np

from baja_sim.bag.fast_decode import _leaves


class FixedLayout:
    """Byte offsets of ``paths`` (float64 leaves, dotted) in messages shaped like ``template``."""

    def __init__(self, template: bytes, msgtype: str, store: Any, paths: list[str]) -> None:
        if template[1] != 1:  # CDR_LE encapsulation
            raise ValueError(f"{msgtype}: template is not little-endian CDR")
        probe = store.deserialize_cdr(bytes(template), msgtype)
        canonical = bytes(store.serialize_cdr(probe, msgtype))  # zero padding (rclpy leaves padding bytes unset)
        if len(canonical) != len(template):
            raise ValueError(f"{msgtype}: the type store serialises the template to another length")
        self.template = np.frombuffer(canonical, dtype=np.uint8)
        leaves = {p: (parent, attr, count) for p, parent, attr, count in _leaves(probe)}
        missing = [p for p in paths if p not in leaves]
        if missing:
            raise ValueError(f"{msgtype}: no float64 leaves {missing}")
        patterns: dict[str, list[bytes]] = {}
        for k, p in enumerate(paths):
            parent, attr, count = leaves[p]
            vals = -(np.arange(max(count, 1), dtype=np.float64) + 1.0 + 64.0 * k) * 1.2345678901e-299
            setattr(parent, attr, float(vals[0]) if count < 0 else vals)
            patterns[p] = [struct.pack("<d", v) for v in vals]
        blob = bytes(store.serialize_cdr(probe, msgtype))
        if len(blob) != len(template):
            raise ValueError(f"{msgtype}: the layout changes with the values")
        self.offsets: dict[str, tuple[int, int]] = {}
        for p, pats in patterns.items():
            first = blob.find(pats[0])
            if (
                first < 0
                or blob.count(pats[0]) != 1
                or any(blob[first + 8 * i : first + 8 * i + 8] != pat for i, pat in enumerate(pats))
            ):
                raise ValueError(f"{msgtype}: leaf {p} not found once in the probe")
            self.offsets[p] = (first, len(pats))

    def encode(self, stamps_ns: np.ndarray, values: dict[str, np.ndarray]) -> np.ndarray:
        """(N, L) uint8: one message per row; ``values[path]`` is (N,) or (N, count)."""
        n = int(stamps_ns.size)
        mat = np.tile(self.template, (n, 1))
        for p, (off, count) in self.offsets.items():
            v = np.ascontiguousarray(np.asarray(values[p], dtype="<f8").reshape(n, count))
            mat[:, off : off + 8 * count] = v.view(np.uint8).reshape(n, 8 * count)
        sec = (stamps_ns // 1_000_000_000).astype("<i4")
        nsec = (stamps_ns % 1_000_000_000).astype("<u4")
        mat[:, 4:8] = sec.reshape(n, 1).view(np.uint8)
        mat[:, 8:12] = nsec.reshape(n, 1).view(np.uint8)
        return mat
