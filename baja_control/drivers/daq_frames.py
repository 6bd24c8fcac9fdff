"""The CAN data logger's frames: encode and decode one logger cycle with the DBC (cantools).

Frame layout, scaling, ranges, ids and the "not measured" codes are those of
``config/can/daq_logger.dbc`` (one source); this module holds only what the DBC cannot
say: which signal carries which element of which :class:`~baja_control.sensing.SensorFrame`
field (:data:`FIELD_SIGNALS`), and the checksum byte 0 / cycle counter bits 8-11, which
:class:`DaqDbc` checks the DBC has. The car's bridge decodes with it; the simulated logger
(:mod:`baja_sim.hardware.daq_logger_sim`) encodes with it.

Decoding checks the length and the checksum and raises
:class:`~baja_control.errors.CanFrameError` with the failed check's kind; encoding refuses a
non-finite or out-of-range value (``ModelInputError``), except NaN in a channel with a
NOT_MEASURED code (the speeds), which is sent as that code.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from baja_control.drivers.checksum import frame_crc
from baja_control.drivers.dbc import FRAME_LENGTH, load_dbc, required_message
from baja_control.errors import CanFrameError, FileFormatError, ModelInputError, brief

#: The DBC's name of the code a channel sends when the logger does not measure it.
NOT_MEASURED = "NOT_MEASURED"
TIME_MESSAGE = "DaqTime"
TIMESTAMP_SIGNAL = "DT_Timestamp"
STATUS_SIGNAL = "DT_ChannelStatus"

#: SensorFrame field -> the (message, signal) of each of its elements, in the field's order
#: (body accelerometers row-major: front-middle XYZ, rear-left XYZ, rear-middle XYZ).
FIELD_SIGNALS: dict[str, tuple[tuple[str, str], ...]] = {
    "damper_pot_m": (
        ("DaqStrokeA", "DSA_Stroke_FL"),
        ("DaqStrokeA", "DSA_Stroke_FR"),
        ("DaqStrokeA", "DSA_Stroke_RL"),
        ("DaqStrokeB", "DSB_Stroke_RR"),
    ),
    "rack_pot_m": (("DaqStrokeB", "DSB_Rack"),),
    "body_accel_mps2": tuple(
        (m, f"{p}_Accel_{a}")
        for m, p in (("DaqBodyAccelFM", "DBF"), ("DaqBodyAccelRL", "DBL"), ("DaqBodyAccelRM", "DBM"))
        for a in "XYZ"
    ),
    "wheel_accel_mps2": (
        ("DaqWheelAccelA", "DWA_Accel_FL"),
        ("DaqWheelAccelA", "DWA_Accel_FR"),
        ("DaqWheelAccelA", "DWA_Accel_RL"),
        ("DaqWheelAccelB", "DWB_Accel_RR"),
    ),
    "gyro_radps": tuple(("DaqGyro", f"DG_Rate_{a}") for a in ("Roll", "Pitch", "Yaw")),
    "imu_euler_rad": tuple(("DaqImuEuler", f"DIE_Angle_{a}") for a in ("Roll", "Pitch", "Yaw")),
    "imu_rate_radps": tuple(("DaqImuRate", f"DIR_Rate_{a}") for a in ("Roll", "Pitch", "Yaw")),
    "imu_accel_mps2": tuple(("DaqImuAccel", f"DIA_Accel_{a}") for a in "XYZ"),
    "vbox_speed_mps": (("DaqSpeed", "DV_VBox"),),
    "cvt_secondary_speed_radps": (("DaqSpeed", "DV_CvtSecondary"),),
}
#: Fields the controllers need (a sample without one of them valid is not a sample); the
#: speeds are recorded for validation only.
CONTROL_FIELDS: tuple[str, ...] = tuple(
    f for f in FIELD_SIGNALS if f not in ("vbox_speed_mps", "cvt_secondary_speed_radps")
)
#: SensorFrame field -> its bit of baja_msgs/DaqSample channel_status (STATUS_*_INVALID).
STATUS_BITS: dict[str, int] = {
    "damper_pot_m": 1,
    "rack_pot_m": 2,
    "body_accel_mps2": 4,
    "wheel_accel_mps2": 8,
    "gyro_radps": 16,
    "imu_euler_rad": 32,
    "imu_rate_radps": 32,
    "imu_accel_mps2": 32,
    "vbox_speed_mps": 64,
    "cvt_secondary_speed_radps": 128,
}

_PREFIX_OF_TIME = "DT"


@dataclass(frozen=True)
class SignalSpec:
    """One value signal: where it goes and what the DBC allows."""

    field: str
    index: int
    message: str
    name: str
    minimum: float
    maximum: float
    scale: float
    #: The physical value of the NOT_MEASURED code, or None if the channel has none.
    not_measured: float | None


@dataclass(frozen=True)
class DecodedFrame:
    """One checked frame: its message, cycle counter and values (signal name -> physical value)."""

    message: str
    counter: int
    values: dict[str, float]


class DaqDbc:
    """The logger's frames from a DBC file; :class:`FileFormatError` (naming the file and the
    message or signal) if it does not match what the bridge needs."""

    def __init__(self, path: str | Path) -> None:
        self.path = str(path)
        db = load_dbc(self.path)
        wanted: dict[str, list[str]] = {TIME_MESSAGE: [TIMESTAMP_SIGNAL, STATUS_SIGNAL]}
        for pairs in FIELD_SIGNALS.values():
            for message, signal in pairs:
                wanted.setdefault(message, []).append(signal)
        self._messages: dict[str, Any] = {}
        self._prefix: dict[str, str] = {}
        for name, signals in wanted.items():
            msg = required_message(db, self.path, name, signals, wanted, "the logger's")
            self._prefix[name] = self._check_layout(msg)
            self._messages[name] = msg
        ids = [m.frame_id for m in self._messages.values()]
        if len(set(ids)) != len(ids):
            raise FileFormatError(f"{self.path}: the logger's {len(ids)} messages need {len(ids)} different ids")
        periods = {m.cycle_time for m in self._messages.values()}
        if len(periods) != 1 or not all(periods):
            raise FileFormatError(
                f"{self.path}: the logger messages' GenMsgCycleTime are "
                f"{sorted(map(str, periods))}; expected one cycle time [ms] for all"
            )
        #: The logger's sample period (GenMsgCycleTime) [s].
        self.period_s: float = float(periods.pop()) * 1e-3
        ts = self._messages[TIME_MESSAGE].get_signal_by_name(TIMESTAMP_SIGNAL)
        if ts.is_signed or ts.offset != 0:
            raise FileFormatError(f"{self.path}: signal '{TIMESTAMP_SIGNAL}' must be unsigned without offset")
        #: One timestamp tick [s] and the timestamp's wrap-around [ticks].
        self.timestamp_tick_s: float = float(ts.scale)
        self.timestamp_modulo: int = 1 << int(ts.length)
        #: Message name -> frame id, in the DBC's cycle order (DaqTime first).
        self.ids: dict[str, int] = {n: self._messages[n].frame_id for n in self._messages}
        self.names_by_id: dict[int, str] = {i: n for n, i in self.ids.items()}
        self.time_id: int = self.ids[TIME_MESSAGE]
        self.signals: dict[str, tuple[SignalSpec, ...]] = {}
        for fld, pairs in FIELD_SIGNALS.items():
            specs = []
            for k, (message, signal) in enumerate(pairs):
                sig = self._messages[message].get_signal_by_name(signal)
                na = None
                for raw, label in (sig.choices or {}).items():
                    if str(label) == NOT_MEASURED:
                        na = float(int(raw) * sig.scale + sig.offset)
                if sig.minimum is None or sig.maximum is None:
                    raise FileFormatError(
                        f"{self.path}: signal '{signal}' of message '{message}' has no "
                        "[min|max] range; expected the channel's full scale"
                    )
                specs.append(
                    SignalSpec(fld, k, message, signal, float(sig.minimum), float(sig.maximum), float(sig.scale), na)
                )
            self.signals[fld] = tuple(specs)
        #: Message name -> the value signals it carries (name -> spec).
        self.by_message: dict[str, dict[str, SignalSpec]] = {n: {} for n in self._messages}
        for specs_ in self.signals.values():
            for s in specs_:
                self.by_message[s.message][s.name] = s

    def _check_layout(self, msg: Any) -> str:
        """Checksum in byte 0 (8 bits) and the cycle counter in bits 8-11; returns the prefix."""
        prefix = msg.name
        for sig in msg.signals:
            if sig.name.endswith("_Checksum"):
                prefix = sig.name[: -len("_Checksum")]
        for sig_name, start, length in ((f"{prefix}_Checksum", 0, 8), (f"{prefix}_Counter", 8, 4)):
            try:
                sig = msg.get_signal_by_name(sig_name)
            except KeyError:
                raise FileFormatError(
                    f"{self.path}: message '{msg.name}' lacks signal '{sig_name}' (checksum in "
                    "byte 0, cycle counter in bits 8-11)"
                ) from None
            if sig.start != start or sig.length != length or sig.byte_order != "little_endian" or sig.is_signed:
                raise FileFormatError(
                    f"{self.path}: signal '{sig_name}' at bit {sig.start}, {sig.length} bits, "
                    f"{sig.byte_order}; expected unsigned little-endian bits {start}.."
                    f"{start + length - 1}"
                )
        return str(prefix)

    @property
    def message_names(self) -> tuple[str, ...]:
        return tuple(self._messages)

    # -- encode (the logger's side) ------------------------------------------------------
    def encode_cycle(
        self, values: Mapping[str, Sequence[float] | float], timestamp_ticks: int, counter: int, channel_status: int = 0
    ) -> list[tuple[int, bytes]]:
        """The frames of one cycle, (id, 8 bytes), DaqTime first. ``values`` maps every
        SensorFrame field of :data:`FIELD_SIGNALS` to its value(s) [SI]; each must be finite and
        within the signal's [min|max] (NaN allowed where the DBC has a NOT_MEASURED code).
        ``timestamp_ticks`` is taken modulo the timestamp's range (the logger's counter wraps)."""
        per_message: dict[str, dict[str, Any]] = {n: {} for n in self._messages}
        for fld, specs in self.signals.items():
            if fld not in values:
                raise ModelInputError(f"logger cycle: field '{fld}' missing; expected all of {list(self.signals)}")
            given: Any = values[fld]
            vals: list[Any] = [given] if isinstance(given, (int, float)) else list(given)
            if len(vals) != len(specs):
                raise ModelInputError(f"logger cycle: field '{fld}' has {len(vals)} values; expected {len(specs)}")
            for spec, v in zip(specs, vals):
                x = float(v)
                message = spec.message
                if math.isnan(x) and spec.not_measured is not None:
                    per_message[message][spec.name] = spec.not_measured
                    continue
                if not (spec.minimum <= x <= spec.maximum):  # also False for NaN
                    raise ModelInputError(
                        f"logger signal {spec.name}: value {brief(x)}; expected a finite "
                        f"{spec.minimum} <= x <= {spec.maximum}"
                    )
                per_message[message][spec.name] = x
        per_message[TIME_MESSAGE][TIMESTAMP_SIGNAL] = (
            int(timestamp_ticks) % self.timestamp_modulo
        ) * self.timestamp_tick_s
        per_message[TIME_MESSAGE][STATUS_SIGNAL] = int(channel_status) & 0xFFFF
        out = []
        for name, msg in self._messages.items():
            p = self._prefix[name]
            sig_values = {f"{p}_Checksum": 0, f"{p}_Counter": int(counter) % 16, **per_message[name]}
            for sig in msg.signals:  # reserved and other signals of the message: 0
                sig_values.setdefault(sig.name, 0)
            payload = bytearray(msg.encode(sig_values, scaling=True, strict=False))
            payload[0] = frame_crc(payload, msg.frame_id)
            out.append((int(msg.frame_id), bytes(payload)))
        return out

    # -- decode (the car's side) ---------------------------------------------------------
    def decode(self, frame_id: int, data: bytes | bytearray) -> DecodedFrame:
        """One frame of a known id; CanFrameError (kind 'length' or 'checksum') if unusable."""
        name = self.names_by_id[frame_id]
        if len(data) != FRAME_LENGTH:
            raise CanFrameError(f"{name} frame 0x{frame_id:03X}: {len(data)} bytes; expected {FRAME_LENGTH}", "length")
        crc = frame_crc(data, frame_id)
        if data[0] != crc:
            raise CanFrameError(
                f"{name} frame 0x{frame_id:03X}: checksum 0x{data[0]:02X}; expected 0x{crc:02X}", "checksum"
            )
        d = self._messages[name].decode(bytes(data), decode_choices=False, scaling=True)
        p = self._prefix[name]
        return DecodedFrame(name, int(d[f"{p}_Counter"]), {k: float(v) for k, v in d.items()})

    def timestamp_ticks(self, frame: DecodedFrame) -> int:
        """The DaqTime frame's timestamp in ticks (exact integer)."""
        return round(frame.values[TIMESTAMP_SIGNAL] / self.timestamp_tick_s)
