import numpy as np
import pytest

from baja_control.graph.validation import SensorLimits, frame_problem
from baja_control.sensing import SensorFrame

G = 9.80665


def good() -> dict:
    return dict(
        time_s=0.0,
        body_accel_mps2=np.tile([0.0, 0.0, G], (3, 1)),
        wheel_accel_mps2=np.full(4, G),
        damper_pot_m=np.zeros(4),
        rack_pot_m=0.0,
        gyro_radps=np.zeros(3),
        imu_euler_rad=np.zeros(3),
        imu_rate_radps=np.zeros(3),
        imu_accel_mps2=np.array([0.0, 0.0, G]),
    )


def test_plausible_frame_passes() -> None:
    assert frame_problem(SensorFrame(**good()), SensorLimits()) is None


@pytest.mark.parametrize(
    ("field", "index", "value", "fragment"),
    [
        ("body_accel_mps2", (1, 2), np.nan, "non-finite"),
        ("wheel_accel_mps2", 3, np.inf, "non-finite"),
        ("damper_pot_m", 0, 0.5, "beyond +-0.2"),
        ("gyro_radps", 2, -25.0, "beyond +-20.0"),
        ("imu_accel_mps2", 0, 1e4, "beyond +-300.0"),
    ],
)
def test_each_bad_channel_is_named(field: str, index, value: float, fragment: str) -> None:
    kw = good()
    arr = np.array(kw[field], dtype=float)
    arr[index] = value
    kw[field] = arr
    problem = frame_problem(SensorFrame(**kw), SensorLimits())
    assert problem is not None and f"'{field}'" in problem and fragment in problem


def test_rack_scalar_is_checked() -> None:
    kw = good()
    kw["rack_pot_m"] = float("nan")
    assert "rack_pot_m" in frame_problem(SensorFrame(**kw), SensorLimits())
