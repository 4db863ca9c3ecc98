rosbag2_bagfile_information:
  compression_format: ''
  compression_mode: ''
  custom_data:
    description: Synthetic anchor installation from anchor_predictor's drop 
      simulator (scripts/make_synthetic_field.py); not a field record.
    generator: anchor_predictor.sim.drop.simulate_drop
    simulation: '{"altimeter_noise": 0.05, "altimeter_rate": 10.0, "drop_height":
      35.0, "hang_time": 2.0, "heave_amplitude": 0.15, "heave_period": 8.0, "imu_offset":
      0.047, "imu_rate": 20.0, "rest_time": 1.0, "seed": 14, "speed_drift": 0.01,
      "speed_noise": 0.03}'
    synthetic: 'true'
    truth: '{"anchor.drag_coefficient": 0.9, "soil.adhesion_factor": 0.3, "soil.rate_parameter":
      0.15, "soil.strength_scale": 1.3}'
  duration:
    nanoseconds: 8396379493
  files:
  - duration:
      nanoseconds: 8396379493
    message_count: 219
    path: drop4.mcap
    starting_time:
      nanoseconds_since_epoch: 1780010800002362448
  message_count: 219
  relative_file_paths:
  - drop4.mcap
  ros_distro: rosbags
  starting_time:
    nanoseconds_since_epoch: 1780010800002362448
  storage_identifier: mcap
  topics_with_message_count:
  - message_count: 51
    topic_metadata:
      name: /drop_height
      offered_qos_profiles:
      - avoid_ros_namespace_conventions: false
        deadline:
          nsec: 0
          sec: 0
        depth: 5
        durability: volatile
        history: keep_last
        lifespan:
          nsec: 0
          sec: 0
        liveliness: automatic
        liveliness_lease_duration:
          nsec: 0
          sec: 0
        reliability: best_effort
      serialization_format: cdr
      type: sensor_msgs/msg/Range
      type_description_hash: 
        RIHS01_b42b62562e93cbfe9d42b82fe5994dfa3d63d7d5c90a317981703f7388adff3a
  - message_count: 168
    topic_metadata:
      name: /speed
      offered_qos_profiles:
      - avoid_ros_namespace_conventions: false
        deadline:
          nsec: 0
          sec: 0
        depth: 5
        durability: volatile
        history: keep_last
        lifespan:
          nsec: 0
          sec: 0
        liveliness: automatic
        liveliness_lease_duration:
          nsec: 0
          sec: 0
        reliability: best_effort
      serialization_format: cdr
      type: geometry_msgs/msg/TwistStamped
      type_description_hash: 
        RIHS01_5f0fcd4f81d5d06ad9b4c4c63e3ea51b82d6ae4d0558f1d475229b1121db6f64
  - message_count: 0
    topic_metadata:
      name: /soil
      offered_qos_profiles:
      - avoid_ros_namespace_conventions: false
        deadline:
          nsec: 0
          sec: 0
        depth: 10
        durability: volatile
        history: keep_last
        lifespan:
          nsec: 0
          sec: 0
        liveliness: automatic
        liveliness_lease_duration:
          nsec: 0
          sec: 0
        reliability: reliable
      serialization_format: cdr
      type: std_msgs/msg/String
      type_description_hash: 
        RIHS01_df668c740482bbd48fb39d76a70dfd4bd59db1288021743503259e948f6b1a18
  version: 9
