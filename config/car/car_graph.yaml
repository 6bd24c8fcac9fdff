# The car-side processes: what the vehicle launch file (launch/baja_vehicle.launch.py) and the
# launch-free rehearsal (`baja car run --hardware-sim`) start, with the same bring-up, respawn
# and shutdown policy. Read by baja_control.graph.car_graph.load_car_graph (typed, frozen,
# every key checked). Parameter files are names in the configuration directory (config/).
# The CAN channel of each CAN node is its parameter file's `bus.channel` (config/can.yaml);
# the interfaces' bit rates and restart times are the deployment's (config/systemd/deploy.yaml).
#
# Per process:
#   executable   the package's executable (setup.py NODES)
#   nodes        the ROS nodes it runs (names relative to the graph's namespace)
#   parameters   parameter files, in order
#   policy       required: its exit ends the graph (non-zero exit, the unit restarts it)
#                respawn: started again respawn_delay_s after it exits
#   managed      its lifecycle nodes: configured and activated by the supervisor at every start
#   realtime     priority: SCHED_FIFO priority [1..99] (0: normal scheduling), at most the unit's
#                LimitRTPRIO (config/systemd/deploy.yaml rt_priority); cpus: the CPUs it pins itself
#                to (taskset; [] = the unit's cpu_affinity). The one source of both: the unit only caps
#                and places (`baja-deploy systemd` refuses a priority above rt_priority, or a
#                normal-priority process pinned outside cpu_affinity; `baja-deploy check` fails a
#                CPU that is not online).
#   record       true: the recorder (gets the bag path; left out with record:=false)

memory:
  mlockall: true        # lock every page of the car-side processes (mlockall MCL_CURRENT|MCL_FUTURE)
  mlockall_required: false  # true: a process that cannot lock its memory exits (false: one warning line)
  gc_freeze: true       # gc.freeze() after start-up: what was built at start never costs a collection

supervisor:
  executable: lifecycle_manager
  poll_period_s: 0.25   # s, assumption: a respawned or failed managed node is found within 250 ms
  timeout_s: 60.0       # s, assumption: start-up (imports, numba cache) of a managed node's process

processes:
  - name: control_stack
    executable: control_stack
    nodes: [system_controller, damper_controller]
    parameters: [control.yaml, graph.yaml]
    policy: required
    managed: [damper_controller]
    # priority, assumption: the kernel's IRQ threads' default (50), the priority of the measured
    # budget in docs/hardware.md; cpus: CPU 1, kept for real time (cpu_affinity [0] holds the rest)
    realtime: {priority: 50, cpus: [1]}

  - name: damper_driver
    executable: damper_driver
    nodes: [damper_driver]
    parameters: [can.yaml]
    policy: respawn
    respawn_delay_s: 2.0   # s, assumption: long enough for a SocketCAN link or a USB adapter to come back
    managed: [damper_driver]
    # on the critical path, on the control stack's CPU: bridge -> controller -> driver run one
    # after another in each period, so one CPU loses no parallelism, and at equal SCHED_FIFO
    # priority none preempts another mid-step; CPU 0 keeps launch, supervisor and recorder away
    realtime: {priority: 50, cpus: [1]}

  - name: daq_bridge
    executable: daq_bridge
    nodes: [daq_bridge]
    parameters: [can.yaml]
    policy: respawn
    respawn_delay_s: 2.0   # s, assumption: as the damper driver
    managed: []
    realtime: {priority: 50, cpus: [1]}   # on the critical path (the samples the controller waits for): as the driver

  - name: recorder
    executable: recorder
    nodes: [recorder]
    parameters: [control.yaml, graph.yaml]
    policy: respawn        # a lost recorder never stops control; each start writes its own bag (<bag>, <bag>.1, ...)
    respawn_delay_s: 1.0   # s, assumption: the dead recorder's files are closed by the kernel; a full disk is not retried in a busy loop
    managed: []
    realtime: {priority: 0, cpus: []}   # normal priority on the unit's cpu_affinity: disk writes stay off CPU 1
    record: true
