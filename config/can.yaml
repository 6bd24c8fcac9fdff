# The CAN nodes of the car (SI units), ROS 2 parameter-file layout: the damper driver and
# the sensor bridge. Read by the damper_driver and daq_bridge nodes (--ros-args --params-file
# config/can.yaml) and offline through baja_control.params.load_params. Every key is declared
# with unit, range and source in baja_control/drivers/params.py (damper_driver) and
# baja_control/drivers/daq_params.py (daq_bridge); the comment beside each value repeats its
# [unit] and source. Frame layouts, scaling, checksums and periods: config/can/damper_driver.dbc
# (the board's own timeout) and config/can/daq_logger.dbc (the logger's 10 ms cycle).
# "study" is the dissertation "Controllable suspension design using magnetorheological fluid", University of Pretoria.

/**/damper_driver:
  ros__parameters:
    dbc_file: can/damper_driver.dbc   # the board's frames (the project's design)
    fail_safe_current_a: 0.0          # A, study Ch. 5.4 ride mode: 0 A = MR off (the damper controller's 'soft' fail-safe)
    heartbeat_period_s: 0.02          # s, assumption: re-send at least this often (below the board's own 40 ms timeout, DBC BoardCommandTimeout)
    command_timeout_s: 0.035          # s, assumption: 3 control periods without control/damper_current plus margin (as the damper controller's 35 ms watchdog)
    board_timeout_s: 0.05             # s, assumption: 5 status periods (10 ms) without any board frame
    feedback_timeout_s: 0.05          # s, assumption: 5 status periods without a valid frame of each status message
    recovery_hold_s: 0.1              # s, assumption: every cause clear this long before leaving the fail-safe
    bus:
      interface: socketcan            # socketcan on the car; virtual (in-process) in tests and with the simulated board
      channel: can0                   # assumption: the board on the first CAN port, 500 kbit/s
      host: 127.0.0.1                 # socketcand only (the desk rehearsal's loopback server, baja car run); unused on socketcan
      port: 29536                     # socketcand only: its TCP port (baja car run sets the rig's)
    graph:
      vehicle_file: vehicle.yaml      # the MR damper's ratings (mr_damper: 2 A, 5 -> 7 ohm, 12 V)
      poll_period_s: 0.005            # s, assumption: the bus is read every 5 ms (half the status period)
      status_rate_hz: 10.0            # Hz, assumption: /diagnostics rate
      bus_retry_period_s: 1.0         # s, assumption: a bus that cannot be opened is tried again this often (BUS_OFF meanwhile)

/**/daq_bridge:
  ros__parameters:
    dbc_file: can/daq_logger.dbc      # the logger's frames (the project's design)
    cycle_timeout_s: 0.02             # s, assumption: a cycle still missing frames 2 logger periods (10 ms, DBC) after its first frame is incomplete
    stale_timeout_s: 0.05             # s, assumption: 5 logger periods without a complete sample = stale (/diagnostics ERROR)
    rate_tolerance_s: 0.002           # s, assumption: consecutive logger stamps within 2 ms (20 % of 10 ms) of the counter's cycles x period
    max_clock_drift: 0.001            # s/s, assumption: logger and vehicle computer clocks differ in rate by at most 1000 ppm
    max_stamp_lag_s: 0.05             # s, assumption: frames this much later than the smallest delay seen, resync_cycles in a row = the clocks stepped
    resync_cycles: 10                 # 1, assumption: 10 cycles (100 ms) in a row late before the offset is measured again
    bus:
      interface: socketcan            # socketcan on the car; virtual (in-process) in tests and in the HIL rehearsal
      channel: can1                   # assumption: the logger on its own CAN port at 1 Mbit/s (13 frames per 10 ms, ~16 % load)
      host: 127.0.0.1                 # socketcand only (the desk rehearsal's loopback server, baja car run); unused on socketcan
      port: 29536                     # socketcand only: its TCP port (baja car run sets the rig's)
    graph:
      output: daq                     # daq: one sensors/daq message per sample (the controllers' default input) | per_sensor
      status_rate_hz: 10.0            # Hz, assumption: /diagnostics rate
      bus_retry_period_s: 1.0         # s, assumption: a bus that cannot be opened is tried again this often (ERROR meanwhile)
