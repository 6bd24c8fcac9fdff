# The damper driver over CAN (SI units), ROS 2 parameter-file layout. Read by the
# damper_driver node (--ros-args --params-file config/can.yaml) and offline through
# baja_control.params.load_params. Every key is declared with unit, range and source in
# baja_control/drivers/params.py; the comment beside each value repeats its [unit] and source.
# Frame layout, scaling, the checksum and the board's own timeout: config/can/damper_driver.dbc.

/**/damper_driver:
  ros__parameters:
    dbc_file: can/damper_driver.dbc   # the board's frames (the project's design)
    fail_safe_current_a: 0.0          # A, seed Ch. 5.4 ride mode: 0 A = MR off (the damper controller's 'soft' fail-safe)
    heartbeat_period_s: 0.02          # s, assumption: re-send at least this often (the board times out at 100 ms)
    command_timeout_s: 0.05           # s, assumption: 5 control periods without control/damper_current
    board_timeout_s: 0.05             # s, assumption: 5 status periods (10 ms) without any board frame
    feedback_timeout_s: 0.05          # s, assumption: 5 status periods without a valid frame of each status message
    recovery_hold_s: 0.1              # s, assumption: every cause clear this long before leaving the fail-safe
    bus:
      interface: socketcan            # socketcan on the car; virtual (in-process) in tests and with the simulated board
      channel: can0                   # assumption: the board on the first CAN port, 500 kbit/s
    graph:
      vehicle_file: vehicle.yaml      # the MR damper's ratings (mr_damper: 2 A, 5 -> 7 ohm, 12 V)
      poll_period_s: 0.005            # s, assumption: the bus is read every 5 ms (half the status period)
      status_rate_hz: 10.0            # Hz, assumption: /diagnostics rate
      bus_retry_period_s: 1.0         # s, assumption: a bus that cannot be opened is tried again this often (BUS_OFF meanwhile)
