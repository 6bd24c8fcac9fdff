"""Checksum and rolling counter of the damper-driver CAN frames (config/can/damper_driver.dbc).

CRC-8/SAE-J1850: polynomial 0x1D, initial value 0xFF, final XOR 0xFF (check value 0x4B for
b"123456789"), over payload bytes 1..7 followed by the low byte of the frame identifier
(the data identifier: a frame copied under another identifier fails the check). Byte 0
holds the CRC. The counter is 4 bits, +1 modulo 16 per frame.
"""

from __future__ import annotations

POLY = 0x1D
INIT = 0xFF
XOR_OUT = 0xFF
COUNTER_MODULO = 16


def _table() -> tuple[int, ...]:
    out = []
    for byte in range(256):
        crc = byte
        for _ in range(8):
            crc = ((crc << 1) ^ POLY) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
        out.append(crc)
    return tuple(out)


_TABLE = _table()


def crc8_j1850(data: bytes | bytearray) -> int:
    """CRC-8/SAE-J1850 of ``data`` (0..255)."""
    crc = INIT
    table = _TABLE
    for byte in data:
        crc = table[crc ^ byte]
    return crc ^ XOR_OUT


def frame_crc(payload: bytes | bytearray, frame_id: int) -> int:
    """The checksum byte 0 of an 8-byte frame must hold: CRC over bytes 1..7 + the id's low byte."""
    crc = INIT
    table = _TABLE
    for i in range(1, 8):
        crc = table[crc ^ payload[i]]
    crc = table[crc ^ (frame_id & 0xFF)]
    return crc ^ XOR_OUT


def next_counter(counter: int) -> int:
    """The rolling counter after ``counter``."""
    return (counter + 1) % COUNTER_MODULO


def counter_step(previous: int, current: int) -> int:
    """Frames from ``previous`` to ``current`` modulo 16: 1 in order, 0 repeated, k > 1 means
    k - 1 frames were lost (or the sender restarted)."""
    return (current - previous) % COUNTER_MODULO
