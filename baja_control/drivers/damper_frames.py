"""The damper-driver board's CAN frames: encode and decode with the DBC (cantools).

The frame layout, scaling and ids are those of ``config/can/damper_driver.dbc`` (one
source: nothing here repeats a bit position or a scale, except the checksum byte 0 and the
counter's bits 8-11, which :meth:`DamperDbc.__init__` checks the DBC has). Both ends use
this codec: the car's driver (command out, status in) and the simulated board (command in,
status out). Every decode checks the length and the checksum and raises
:class:`~baja_control.errors.CanFrameError` with the failed check's kind; encoding refuses
a non-finite or out-of-range value (never a NaN on the bus).

Corner order [FL, FR, RL, RR]; currents [A] >= 0, resistances [ohm], voltage [V].
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from baja_control.drivers.checksum import frame_crc
from baja_control.drivers.dbc import FRAME_LENGTH, load_dbc, required_message
from baja_control.errors import CanFrameError, FileFormatError, ModelInputError, brief

CORNERS: tuple[str, ...] = ("FL", "FR", "RL", "RR")

#: DC_Mode / DS1_OutputMode values.
MODE_SAFE = 0
MODE_CURRENT = 1
COMMAND_MODES = (MODE_SAFE, MODE_CURRENT)

COMMAND = "DamperCommand"
STATUS_CURRENT = "DamperStatusCurrent"
STATUS_COIL = "DamperStatusCoil"

#: Signals the code reads or writes, per message (the DBC may hold more; it must hold these).
_REQUIRED: dict[str, tuple[str, ...]] = {
    COMMAND: ("DC_Checksum", "DC_Counter", "DC_Mode") + tuple(f"DC_Current_{c}" for c in CORNERS),
    STATUS_CURRENT: (
        "DS1_Checksum",
        "DS1_Counter",
        "DS1_OutputMode",
        "DS1_Undervoltage",
        "DS1_CmdTimeout",
        "DS1_CmdChecksumError",
        "DS1_CmdCounterError",
    )
    + tuple(f"DS1_Current_{c}" for c in CORNERS),
    STATUS_COIL: ("DS2_Checksum", "DS2_Counter", "DS2_SupplyVoltage")
    + tuple(f"DS2_{kind}_{c}" for kind in ("Resistance", "OpenCoil", "Short", "OverTemp") for c in CORNERS),
}
_PREFIX = {COMMAND: "DC", STATUS_CURRENT: "DS1", STATUS_COIL: "DS2"}

#: Per-corner values [FL, FR, RL, RR] as the encoders take them: a sequence or an array.
_Floats = Sequence[float] | npt.NDArray[np.float64]
_Flags = Sequence[bool] | npt.NDArray[np.bool_]


@dataclass(frozen=True)
class CommandFrame:
    """A decoded command frame (what the board received)."""

    counter: int
    mode: int
    current_a: tuple[float, ...]


@dataclass(frozen=True)
class CurrentStatus:
    """A decoded DamperStatusCurrent frame."""

    counter: int
    output_mode: int
    undervoltage: bool
    command_timeout: bool
    command_checksum_error: bool
    command_counter_error: bool
    current_a: tuple[float, ...]


@dataclass(frozen=True)
class CoilStatus:
    """A decoded DamperStatusCoil frame; ``resistance_ohm`` is 0 where not measurable."""

    counter: int
    supply_voltage_v: float
    resistance_ohm: tuple[float, ...]
    resistance_valid: tuple[bool, ...]
    open_coil: tuple[bool, ...]
    short_circuit: tuple[bool, ...]
    over_temperature: tuple[bool, ...]


#: The command message's attribute holding the board's own command timeout [ms].
COMMAND_TIMEOUT_ATTRIBUTE = "BoardCommandTimeout"


def _attribute_ms(msg: Any, name: str, path: str) -> float:
    """A positive message attribute in ms, as s; FileFormatError naming the file if absent or not > 0."""
    specifics = getattr(msg, "dbc", None)
    attrs = getattr(specifics, "attributes", None) or {}
    attr = attrs.get(name)
    value = getattr(attr, "value", None)
    if not isinstance(value, int | float) or isinstance(value, bool) or not value > 0:
        raise FileFormatError(
            f"{path}: message {msg.name} attribute {name} is {value!r}; expected a time > 0 [ms] (BA_ {name!r} BO_ "
            f"{msg.frame_id} <ms>;)"
        )
    return float(value) * 1e-3


class DamperDbc:
    """The board's frames from a DBC file; :class:`FileFormatError` if it does not match."""

    def __init__(self, path: str | Path) -> None:
        self.path = str(path)
        db = load_dbc(self.path)
        self._messages: dict[str, Any] = {}
        for name, signals in _REQUIRED.items():
            msg = required_message(db, self.path, name, signals, _REQUIRED, "the board's")
            self._check_layout(msg, _PREFIX[name])
            self._messages[name] = msg
        self.command_id: int = self._messages[COMMAND].frame_id
        self.current_status_id: int = self._messages[STATUS_CURRENT].frame_id
        self.coil_status_id: int = self._messages[STATUS_COIL].frame_id
        if len({self.command_id, self.current_status_id, self.coil_status_id}) != 3:
            raise FileFormatError(f"{self.path}: the board's three messages need three different ids")
        cmd = self._messages[COMMAND]
        self.max_command_current_a: float = float(cmd.get_signal_by_name("DC_Current_FL").maximum)
        self.current_resolution_a: float = float(cmd.get_signal_by_name("DC_Current_FL").scale)
        coil = self._messages[STATUS_COIL]
        #: A resistance at this value (the signal's maximum) means "not measurable".
        self.resistance_unavailable_ohm: float = float(coil.get_signal_by_name("DS2_Resistance_FL").maximum)
        periods = {self._messages[n].cycle_time for n in (STATUS_CURRENT, STATUS_COIL)}
        if len(periods) != 1 or not all(periods):
            raise FileFormatError(
                f"{self.path}: the status messages' GenMsgCycleTime are {sorted(map(str, periods))}; "
                "expected one cycle time [ms] for both"
            )
        #: The board's status period (GenMsgCycleTime of the status messages) [s].
        self.status_period_s: float = periods.pop() * 1e-3
        #: The board's own command timeout (the command message's BoardCommandTimeout) [s]: no
        #: valid command for this long and the board drives every channel to its safe current.
        self.command_timeout_s: float = _attribute_ms(self._messages[COMMAND], COMMAND_TIMEOUT_ATTRIBUTE, self.path)
        self._command_names = tuple(f"DC_Current_{c}" for c in CORNERS)

    def _check_layout(self, msg: Any, prefix: str) -> None:
        """Checksum in byte 0 (8 bits) and counter in bits 8-11: the CRC code writes byte 0."""
        for sig_name, start, length in ((f"{prefix}_Checksum", 0, 8), (f"{prefix}_Counter", 8, 4)):
            sig = msg.get_signal_by_name(sig_name)
            if sig.start != start or sig.length != length or sig.byte_order != "little_endian" or sig.is_signed:
                raise FileFormatError(
                    f"{self.path}: signal '{sig_name}' at bit {sig.start}, {sig.length} bits, "
                    f"{sig.byte_order}; expected unsigned little-endian bits {start}.."
                    f"{start + length - 1}"
                )

    # -- helpers ---------------------------------------------------------------------------
    def _seal(self, frame_id: int, payload: bytes) -> bytes:
        data = bytearray(payload)
        data[0] = frame_crc(data, frame_id)
        return bytes(data)

    def _open(self, name: str, frame_id: int, data: bytes | bytearray) -> dict[str, Any]:
        if len(data) != FRAME_LENGTH:
            raise CanFrameError(f"{name} frame 0x{frame_id:03X}: {len(data)} bytes; expected {FRAME_LENGTH}", "length")
        crc = frame_crc(data, frame_id)
        if data[0] != crc:
            raise CanFrameError(
                f"{name} frame 0x{frame_id:03X}: checksum 0x{data[0]:02X}; expected 0x{crc:02X}", "checksum"
            )
        decoded: dict[str, Any] = self._messages[name].decode(bytes(data), decode_choices=False, scaling=True)
        return decoded

    # -- command (car -> board) ------------------------------------------------------------
    def encode_command(self, current_a: _Floats, mode: int, counter: int) -> bytes:
        """The command frame's 8 bytes. ``current_a`` must be finite and within the DBC's range
        (the driver clamps before); a NaN, Inf or out-of-range value raises ModelInputError."""
        if len(current_a) != len(CORNERS):
            raise ModelInputError(
                f"command currents: {len(current_a)} values; expected {len(CORNERS)} [FL, FR, RL, RR]"
            )
        values: dict[str, Any] = {"DC_Checksum": 0, "DC_Counter": int(counter), "DC_Mode": int(mode)}
        hi = self.max_command_current_a
        for name, i in zip(self._command_names, current_a):
            v = float(i)
            if not (0.0 <= v <= hi):  # also False for NaN
                raise ModelInputError(f"command current {name}: value {brief(v)}; expected a finite 0 <= I <= {hi} [A]")
            values[name] = v
        if mode not in COMMAND_MODES:
            raise ModelInputError(f"command mode: value {brief(mode)}; expected one of {list(COMMAND_MODES)}")
        return self._seal(self.command_id, self._messages[COMMAND].encode(values, scaling=True, strict=True))

    def decode_command(self, data: bytes | bytearray) -> CommandFrame:
        """A received command frame; CanFrameError if its length, checksum, mode or a current is invalid."""
        d = self._open(COMMAND, self.command_id, data)
        mode = int(d["DC_Mode"])
        if mode not in COMMAND_MODES:
            raise CanFrameError(f"command frame: reserved mode {mode}; expected one of {list(COMMAND_MODES)}", "range")
        currents = tuple(float(d[n]) for n in self._command_names)
        if any(i > self.max_command_current_a + 1e-9 for i in currents):
            raise CanFrameError(
                f"command frame: current {brief(list(currents))} above {self.max_command_current_a} A", "range"
            )
        return CommandFrame(int(d["DC_Counter"]), mode, currents)

    # -- status (board -> car) -------------------------------------------------------------
    def encode_current_status(
        self,
        counter: int,
        output_mode: int,
        current_a: _Floats,
        *,
        undervoltage: bool = False,
        command_timeout: bool = False,
        command_checksum_error: bool = False,
        command_counter_error: bool = False,
    ) -> bytes:
        msg = self._messages[STATUS_CURRENT]
        hi = float(msg.get_signal_by_name("DS1_Current_FL").maximum)
        values: dict[str, Any] = {
            "DS1_Checksum": 0,
            "DS1_Counter": int(counter),
            "DS1_OutputMode": int(output_mode),
            "DS1_Undervoltage": int(undervoltage),
            "DS1_CmdTimeout": int(command_timeout),
            "DS1_CmdChecksumError": int(command_checksum_error),
            "DS1_CmdCounterError": int(command_counter_error),
            "DS1_Reserved": 0,
        }
        for c, i in zip(CORNERS, current_a):
            values[f"DS1_Current_{c}"] = min(max(float(i), 0.0), hi)
        return self._seal(self.current_status_id, msg.encode(values, scaling=True, strict=True))

    def decode_current_status(self, data: bytes | bytearray) -> CurrentStatus:
        d = self._open(STATUS_CURRENT, self.current_status_id, data)
        return CurrentStatus(
            counter=int(d["DS1_Counter"]),
            output_mode=int(d["DS1_OutputMode"]),
            undervoltage=bool(d["DS1_Undervoltage"]),
            command_timeout=bool(d["DS1_CmdTimeout"]),
            command_checksum_error=bool(d["DS1_CmdChecksumError"]),
            command_counter_error=bool(d["DS1_CmdCounterError"]),
            current_a=tuple(float(d[f"DS1_Current_{c}"]) for c in CORNERS),
        )

    def encode_coil_status(
        self,
        counter: int,
        supply_voltage_v: float,
        resistance_ohm: _Floats,
        *,
        open_coil: _Flags = (False,) * 4,
        short_circuit: _Flags = (False,) * 4,
        over_temperature: _Flags = (False,) * 4,
    ) -> bytes:
        """A resistance that is not finite or beyond the signal's range is sent as 'not measurable'."""
        msg = self._messages[STATUS_COIL]
        v_hi = float(msg.get_signal_by_name("DS2_SupplyVoltage").maximum)
        r_na = self.resistance_unavailable_ohm
        values: dict[str, Any] = {
            "DS2_Checksum": 0,
            "DS2_Counter": int(counter),
            "DS2_SupplyVoltage": min(max(float(supply_voltage_v), 0.0), v_hi),
        }
        for k, c in enumerate(CORNERS):
            r = float(resistance_ohm[k])
            values[f"DS2_Resistance_{c}"] = r if math.isfinite(r) and 0.0 <= r < r_na else r_na
            values[f"DS2_OpenCoil_{c}"] = int(bool(open_coil[k]))
            values[f"DS2_Short_{c}"] = int(bool(short_circuit[k]))
            values[f"DS2_OverTemp_{c}"] = int(bool(over_temperature[k]))
        return self._seal(self.coil_status_id, msg.encode(values, scaling=True, strict=True))

    def decode_coil_status(self, data: bytes | bytearray) -> CoilStatus:
        d = self._open(STATUS_COIL, self.coil_status_id, data)
        r_na = self.resistance_unavailable_ohm
        raw_r = [float(d[f"DS2_Resistance_{c}"]) for c in CORNERS]
        valid = tuple(r < r_na - 1e-9 for r in raw_r)
        return CoilStatus(
            counter=int(d["DS2_Counter"]),
            supply_voltage_v=float(d["DS2_SupplyVoltage"]),
            resistance_ohm=tuple(r if ok else 0.0 for r, ok in zip(raw_r, valid)),
            resistance_valid=valid,
            open_coil=tuple(bool(d[f"DS2_OpenCoil_{c}"]) for c in CORNERS),
            short_circuit=tuple(bool(d[f"DS2_Short_{c}"]) for c in CORNERS),
            over_temperature=tuple(bool(d[f"DS2_OverTemp_{c}"]) for c in CORNERS),
        )
