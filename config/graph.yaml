# The node graph: scenario and run mode of the simulator, and how each node finds the
# rest of the graph. Given to every node with --params-file, after config/vehicle.yaml
# (simulator) and config/control.yaml (controllers). Units SI; sources in the declaring
# classes (baja_sim/desk_graph/node_params.py, baja_control/graph/node_params.py); "study" is the
# dissertation "Controllable suspension design using magnetorheological fluid" (University
# of Pretoria).
/**/vehicle_simulator:
  ros__parameters:
    scenario:
      maneuver: ride               # ride | single_lane_change | slalom | double_lane_change | bump
      road: belgian_block          # measured Belgian block (shared/data/roads), iso8608:A..H, bump, flat
      speed_kmh: 25.0              # km/h, study Ch. 5.2.2: 23-26 km/h
      duration_s: 0.0              # s; 0 = the manoeuvre's own length (ride and bump: 15 s)
      seed: 0
    sim:
      mode: lockstep               # lockstep (sim time, repeatable) | realtime (wall clock)
      plant: ideal                 # ideal (forces delivered exactly) | bouc_wen (damper model)
      state_period_s: 0.001        # s, sim/state at every integration step (1 kHz)
      control_period_s: 0.01       # s, 100 Hz sensors and control (study Ch. 4.4.1)
      command_latency_s: 0.01      # s, lockstep: one control period, as offline
      lockstep_timeout_s: 2.0      # s
      # wait until every consumer (and the recorder) of each topic is discovered
      required_subscribers: ["sim/truth_block:2", "sim/state:1", "sensors/daq:2",
                             "control/force_demand:2", "control/damper_current:2"]
      startup_timeout_s: 30.0      # s
      wait_for_chain: true
      exit_when_done: true
/**/sensor_emulator:
  ros__parameters:
    graph:
      vehicle_file: vehicle.yaml
/**/system_controller:
  ros__parameters:
    graph:
      vehicle_file: vehicle.yaml
      estimator: sensors           # sensors (Table 4-2 channels) | truth (sim/state)
      status_rate_hz: 10.0
      error_after_rejections: 10   # [1] sensor samples rejected in a row before the status is ERROR (0.1 s at 100 Hz)
/**/damper_controller:
  ros__parameters:
    graph:
      vehicle_file: vehicle.yaml
      status_rate_hz: 10.0
/**/recorder:
  ros__parameters:
    bag_path: bags/latest
    include_clock: true
    wake_interval_s: 0.05  # [s] take what arrived at most this often (0: wake per message)
