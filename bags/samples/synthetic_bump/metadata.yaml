rosbag2_bagfile_information:
  version: 9
  storage_identifier: mcap
  relative_file_paths:
  - synthetic_bump.mcap
  starting_time:
    nanoseconds_since_epoch: 0
  duration:
    nanoseconds: 6000000000
  message_count: 3005
  topics_with_message_count:
  - topic_metadata:
      name: /sensors/suspension
      type: baja_msgs/msg/SuspensionSensors
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 100
        reliability: reliable
        durability: volatile
        deadline:
          sec: 0
          nsec: 0
        lifespan:
          sec: 0
          nsec: 0
        liveliness: system_default
        liveliness_lease_duration:
          sec: 0
          nsec: 0
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_38fea7f2fc3a27373975a103b899e9fa3f06bc624f7ae80a72df51f719f6344a
    message_count: 601
  - topic_metadata:
      name: /sensors/accelerometers
      type: baja_msgs/msg/Accelerometers
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 100
        reliability: reliable
        durability: volatile
        deadline:
          sec: 0
          nsec: 0
        lifespan:
          sec: 0
          nsec: 0
        liveliness: system_default
        liveliness_lease_duration:
          sec: 0
          nsec: 0
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_30739eb14190f62566c1b3e2638752833fa2ac7745e8ea645ec15096ef4ff804
    message_count: 601
  - topic_metadata:
      name: /imu/data
      type: sensor_msgs/msg/Imu
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 100
        reliability: reliable
        durability: volatile
        deadline:
          sec: 0
          nsec: 0
        lifespan:
          sec: 0
          nsec: 0
        liveliness: system_default
        liveliness_lease_duration:
          sec: 0
          nsec: 0
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_7d9a00ff131080897a5ec7e26e315954b8eae3353c3f995c55faf71574000b5b
    message_count: 601
  - topic_metadata:
      name: /gyro/data
      type: sensor_msgs/msg/Imu
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 100
        reliability: reliable
        durability: volatile
        deadline:
          sec: 0
          nsec: 0
        lifespan:
          sec: 0
          nsec: 0
        liveliness: system_default
        liveliness_lease_duration:
          sec: 0
          nsec: 0
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_7d9a00ff131080897a5ec7e26e315954b8eae3353c3f995c55faf71574000b5b
    message_count: 601
  - topic_metadata:
      name: /sensors/extra
      type: sensor_msgs/msg/JointState
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 100
        reliability: reliable
        durability: volatile
        deadline:
          sec: 0
          nsec: 0
        lifespan:
          sec: 0
          nsec: 0
        liveliness: system_default
        liveliness_lease_duration:
          sec: 0
          nsec: 0
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_a13ee3a330e346c9d87b5aa18d24e11690752bd33a0350f11c5882bc9179260e
    message_count: 601
  compression_format: ''
  compression_mode: ''
  files:
  - path: synthetic_bump.mcap
    starting_time:
      nanoseconds_since_epoch: 0
    duration:
      nanoseconds: 6000000000
    message_count: 3005
  custom_data: null
  ros_distro: jazzy
