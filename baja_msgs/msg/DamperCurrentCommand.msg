# Coil current commanded to the four MR dampers (LORD RD-8041-1), one control cycle.
#
# Corner order [FL, FR, RL, RR]. Current is always within [0, max current] (2 A for the
# RD-8041-1); a NaN never appears here.

uint8 STATE_NOMINAL=0
# No valid demand within the watchdog timeout: fail-safe current applied.
uint8 STATE_FAILSAFE_STALE=1
# Demand or state contained NaN/Inf or out-of-range values: fail-safe current applied.
uint8 STATE_FAILSAFE_INVALID=2
# Commanded explicitly (e.g. by an operator) to the fail-safe current.
uint8 STATE_FAILSAFE_FORCED=3
# The damper controller is stopping (SIGINT/SIGTERM, deactivation): its last command is the
# fail-safe current, so the driver board does not hold the last nominal current.
uint8 STATE_FAILSAFE_SHUTDOWN=4

# header.stamp: stamp of the sensor sample that caused this command (for latency).
std_msgs/Header header

# Commanded current [A], 0 <= current_a <= max.
float64[4] current_a
# Axial force the damper model predicts at this current and state [N], tension positive.
float64[4] deliverable_force_n
# True where the demand needed more than the maximum current (clamped high).
bool[4] saturated_high
# True where the demand was below what 0 A gives (clamped to 0 A).
bool[4] saturated_low
# True where the thermal / I^2 t budget or the coil supply (12 V over 5-7 ohm) lowered the
# current below the one the inverse model asked for.
bool[4] limited
# Current each coil may carry now [A]: the least of the rated maximum, the supply V / R(T)
# and the I^2 t budget.
float64[4] current_limit_a

# STATE_* of the damper controller.
uint8 failsafe_state
