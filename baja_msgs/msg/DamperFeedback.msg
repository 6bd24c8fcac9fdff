# Feedback of the 4-channel coil current-driver board over CAN (damper_driver node), one
# update per received status pair (about 100 Hz) and at least at the node's status rate.
#
# Corner order [FL, FR, RL, RR]. A coil current driver's output has one sign: currents are
# >= 0. Frame layout, scaling and fault semantics: config/can/damper_driver.dbc.

# Driver states: what the node commands follows from them (OK: the commanded currents;
# every other state: the configured fail-safe current, see `reason`).
uint8 STATE_OK=0
# No frame from the board within the board timeout (also before the first frame).
uint8 STATE_BOARD_MISSING=1
# The CAN controller is bus-off or a frame could not be sent.
uint8 STATE_BUS_OFF=2
# The board's frames arrive but no valid (checksum right, counter advanced) status within
# the feedback timeout.
uint8 STATE_FEEDBACK_STALE=3
# The board reports a fault bit (open coil, short, over-temperature, undervoltage, command
# timeout or rejected commands).
uint8 STATE_BOARD_FAULT=4
# No current command from the damper controller within the command timeout.
uint8 STATE_COMMAND_STALE=5

# Board output modes (DS1_OutputMode).
uint8 OUTPUT_SAFE=0
uint8 OUTPUT_CURRENT=1

# header.stamp: when the newest valid status frame was received (this node's clock): the
# interface's reception timestamp (SocketCAN's kernel time) when it lies within the board
# timeout before the driver took the frame, else the time the driver took it.
std_msgs/Header header

# Coil current measured by the board [A], >= 0, 1 mA resolution.
float64[4] measured_current_a
# Current sent in the newest command frame [A], 0 <= value <= max current (after the
# driver's own clamp; the fail-safe current while the state is not OK).
float64[4] commanded_current_a
# Coil resistance measured by the board [ohm] (5 ohm cold, 7 ohm at 71 degC); 0 where the
# board cannot measure it (resistance_valid false: open coil).
float64[4] coil_resistance_ohm
bool[4] resistance_valid
# Coil temperature from the resistance on the vehicle file's line (5 -> 7 ohm for
# 25 -> 71 degC) [degC]; 0 where resistance_valid is false.
float64[4] coil_temperature_c
# Board supply voltage [V].
float64 supply_voltage_v

# Fault bits reported by the board, per channel.
bool[4] open_coil
bool[4] short_circuit
bool[4] over_temperature
# Board-level fault bits.
bool undervoltage
bool command_timeout
bool command_checksum_error
bool command_counter_error
# OUTPUT_* reported by the board.
uint8 board_output_mode

# STATE_* of the driver, and the cause in words ("" when OK).
uint8 state
string reason

# Counters since start [1]: frames from the board with a wrong checksum, a repeated counter
# (rejected), a counter jump (frames lost, accepted), a wrong length; frames with an id the
# DBC does not name for the board; command frames sent; send failures; fail-safe entries.
uint64 bad_checksum_frames
uint64 repeated_counter_frames
uint64 lost_frames
uint64 malformed_frames
uint64 unknown_frames
uint64 frames_sent
uint64 send_errors
uint64 failsafe_entries
