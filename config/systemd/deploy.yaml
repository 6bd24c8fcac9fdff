# Settings of the car's systemd units (`baja-deploy systemd --config config/systemd/deploy.yaml`).
# Plain mapping (not a ROS parameter file); every key is declared with unit, range and source
# in baja_control/deploy/params.py.

# [1] the car's ROS domain; assumption: one car per network, the ROS default domain 0
ros_domain_id: 0
# [-] LOCALHOST: every node on the vehicle computer; SUBNET when a logger runs on a second computer
discovery_range: LOCALHOST
# Each car-side process's SCHED_FIFO priority and CPUs are its `realtime` in
# config/car/car_graph.yaml (the launch file applies them); the two keys below cap and place.
# [1] the unit's LimitRTPRIO: the highest SCHED_FIFO priority any car-graph process may use
# (`baja-deploy systemd` refuses one above it); 50 is the priority of the measured budget in
# docs/hardware.md (bench/bench_graph.py --rt-priority 50)
rt_priority: 50
# [-] the unit's CPUAffinity=: the CPUs of its processes that do not pin themselves (launch,
# supervisor, recorder); a SCHED_FIFO process's realtime.cpus may lie outside it (taskset
# re-pins; they must be online: `baja-deploy check`), a normal-priority one's may not; empty = all
cpu_affinity: [0]
# [-] the state directory: numba cache, bags (must be writable by `user`)
state_dir: /var/lib/baja
# [-] the ROS log directory (rotated by baja-rotate.timer)
log_dir: /var/log/baja
# [-] DDS profile, relative to the installed share/baja
dds_profile: config/dds/fastdds_shm.xml
# The SocketCAN interfaces the unit configures and brings up before the stack ([] = none);
# every socketcan bus.channel of config/can.yaml must be here (`baja-deploy systemd` and
# `baja-deploy check` refuse otherwise). Each: name; [bit/s] bitrate; [ms] restart_ms, the
# controller's automatic restart after a bus-off (0 would make a bus-off permanent);
# berr_reporting, bus errors as error frames.
can_interfaces:
  # the damper current-driver board (damper_driver), 500 kbit/s (config/can/damper_driver.dbc)
  - {name: can0, bitrate: 500000, restart_ms: 100, berr_reporting: true}
  # the sensor logger (daq_bridge), 1 Mbit/s (config/can.yaml: 13 frames per 10 ms, ~16 % load)
  - {name: can1, bitrate: 1000000, restart_ms: 100, berr_reporting: true}
# [B] bags kept: the oldest recorder-made bags go first beyond this total
bag_budget_bytes: 20000000000
# [1] bags kept at most
bag_budget_count: 200
# [B] ROS logs kept: the oldest go first beyond this total
log_budget_bytes: 500000000
# [s] ROS logs older than this are removed (30 days)
log_max_age_s: 2592000.0
