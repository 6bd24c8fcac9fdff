"""Grid axes from ``START:STOP:STEP`` strings (STOP inclusive) and sweep points."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

from baja_control.errors import ConfigError
from baja_control.numbers import is_number_text

#: Most values of one grid axis.
MAX_AXIS_VALUES = 100000


def parse_range(text: str, name: str = "range") -> list[float]:
    """``"0:4000:200"`` -> [0, 200, ..., 4000] (STOP included when on the grid).

    A single number ``"1200"`` is a one-point axis. Values are rounded to 12 significant
    digits so 0.1-steps do not accumulate binary drift (0.30000000000000004).
    """
    parts = [p.strip() for p in str(text).strip().split(":")]
    if any(p.lower().lstrip("+-") in ("inf", "infinity", "nan") for p in parts):
        raise ConfigError(f"{name}: {text!r} has a non-finite value; expected finite numbers")
    if not all(is_number_text(p) for p in parts):  # strict ASCII grammar: no 1_0, no non-ASCII digits
        raise ConfigError(
            f"{name}: {text!r} is not START:STOP:STEP (or one number); expected numbers in ASCII digits like 0:2000:400"
        )
    nums = [float(p) for p in parts]
    if not all(math.isfinite(v) for v in nums):
        raise ConfigError(f"{name}: {text!r} has a non-finite value; expected finite numbers")
    if len(nums) == 1:
        return [nums[0]]
    if len(nums) != 3:
        raise ConfigError(f"{name}: {text!r} has {len(nums)} fields; expected START:STOP:STEP")
    start, stop, step = nums
    if step <= 0.0:
        raise ConfigError(f"{name}: step {step!r} in {text!r}; expected STEP > 0")
    if stop < start:
        raise ConfigError(f"{name}: STOP {stop!r} < START {start!r} in {text!r}; expected START <= STOP")
    count = math.floor((stop - start) / step + 1e-9) + 1.0  # a float: 1e-300 steps give 1e300 values
    if count > MAX_AXIS_VALUES:
        raise ConfigError(f"{name}: {text!r} gives {count:.4g} values; expected at most {MAX_AXIS_VALUES}")
    n = int(count)
    return [float(f"{start + i * step:.12g}") for i in range(n)]


@dataclass(frozen=True)
class SweepPoint:
    """One grid point (gains vertical N s/m, c_fac 0..1, bias a of eq. 8)."""

    test: str
    control: str
    gain: float
    c_fac: float
    bias: float
    damper: str
    estimator: str

    def key(self) -> str:
        return (
            f"{self.test}|{self.control}|{self.gain:.9g}|{self.c_fac:.9g}|{self.bias:.9g}|"
            f"{self.damper}|{self.estimator}"
        )

    def as_dict(self) -> dict:
        return asdict(self)
