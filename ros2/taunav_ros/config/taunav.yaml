# Every parameter of taunav's ROS 2 nodes at its default; a test keeps it in step.
# Regenerate: python -m taunav.ros.ros2.parameters > ros2/taunav_ros/config/taunav.yaml
# Optional keys unset by default (set them to a value to use one) are listed per node.
#   optical_flow: perception.lk_epsilon_px, perception.lk_max_iterations, perception.lk_max_level, perception.lk_window_px, perception.noise_std_gray
#   combined: perception.lk_epsilon_px, perception.lk_max_iterations, perception.lk_max_level, perception.lk_window_px, perception.noise_std_gray
#   sim: camera.focal_x_px, camera.focal_y_px, camera.principal_x_px, camera.principal_y_px, sensor.blur_samples, sensor.drop_probability, sensor.exposure_s, sensor.gain_jitter, sensor.gamma, sensor.noise_std_gray, sensor.shading, sensor.shading_falloff_m, sensor.vignetting
/**/optical_flow:
  ros__parameters:
    perception:
      detector: orb
      exposure_compensation: true
      fast_threshold: 20
      fb_check: local
      fb_threshold_px: 0.5
      flow_significance: 3.0
      flow_span_s: 0.1
      lk_min_eig_threshold: 0.0001
      max_features:
      - 250
      - 150
      - 250
      min_distance_px: 5
      mode: tracked
      noise_eig_factor: 3.0
      noise_fast_factor: 6.0
      orb_levels: 8
      redetect_fraction: 0.5
      redetect_interval_frames: 10
      shi_tomasi_quality: 0.01
    ros:
      image_transport: raw
/**/tau_computation:
  ros__parameters:
    perception:
      derotation: none
    tau:
      approach_fraction: 0.5
      approach_min_pxps: 3.0
      early_trim_fraction: 0.3
      early_window_s: 0.0
      feature_position: current
      min_count: 10
      trim_fraction: 0.15
    layout: reference
    node:
      undistort: false
      yaw_rate_max_age_s: 0.2
    ros:
      use_camera_info: true
      yaw_rate_source: imu
/**/controller:
  ros__parameters:
    spa:
      alpha_s: 0.4
      beta_s: 0.25
      continuous_window_s: 0.1
      enabled: true
      min_frames: 1
      settle_s: 0.05
    laws:
      c_max_s: 20.0
      c_min_s: 0.3
      c_mode: fixed
      c_single_wall_s: 2.0
      k_single_wall: 0.5
      kf: 0.2
      kf_turn: 1.3
      km: 0.1
      km_turn: 1.0
      reference_hfov_deg: 122.0
      reference_speed_mps: 0.5
      speed_max_mps: 2.0
      yaw_rate_max_radps: 1.0
    scene:
      confirm_count: 2
      corner_centre_tau_s: 4.0
      corner_turn_rad: 0.785
      obstacle_balance_s: 0.5
      obstacle_centre_tau_s: 3.5
      obstacle_confirm_count: 1
      obstacle_inner_ratio: 0.85
      opening_jump_s: 2.0
      opening_memory_s: 8.0
      turn_centre_tau_s: 6.0
      turn_imbalance_s: 1.0
      urgent_centre_tau_s: 1.0
      wall_across_ratio: 1.6
    safety:
      clock_reset_s: 1.0
      lost_timeout_s: 1.5
    obstacle:
      default_side: left
      emergency_centre_tau_s: 0.6
      enabled: true
      hold_offset: true
      k_offset: 1.0
      max_attempts: 2
      offset: fixed_yaw_rate
      offset_heading_rad: 0.8
      offset_lateral_m: 0.75
      offset_tau_delta_s: 1.0
      offset_timeout_s: 2.0
      offset_yaw_rate_radps: 1.0
      pass_s: 2.0
    recovery:
      back_off_m: 0.3
      clear_centre_tau_s: 3.5
      confirm_count: 2
      creep_m: 0.3
      creep_speed_mps: 0.12
      enabled: true
      max_attempts: 3
      progress_m: 1.0
      stop_centre_tau_s: 1.6
      track_memory: 2
      track_tolerance_fraction: 0.25
      track_tolerance_s: 0.3
      turn_rad: 0.785
      turn_rate_radps: 0.5
      wait_s: 0.5
    movers:
      clear_s: 0.3
      cooldown_s: 5.0
      enabled: false
      max_wait_s: 15.0
      min_features: 40
      rest_min_features: 2
    robot:
      speed_mps: 0.5
    tau:
      approach_fraction: 0.5
      approach_min_pxps: 3.0
      early_trim_fraction: 0.3
      early_window_s: 0.0
      feature_position: current
      min_count: 10
      trim_fraction: 0.15
    layout: reference
    ros:
      tick_hz: 10.0
      use_camera_info: true
      cmd_vel_stamped: false
/**/combined:
  ros__parameters:
    perception:
      derotation: none
      detector: orb
      exposure_compensation: true
      fast_threshold: 20
      fb_check: local
      fb_threshold_px: 0.5
      flow_significance: 3.0
      flow_span_s: 0.1
      lk_min_eig_threshold: 0.0001
      max_features:
      - 250
      - 150
      - 250
      min_distance_px: 5
      mode: tracked
      noise_eig_factor: 3.0
      noise_fast_factor: 6.0
      orb_levels: 8
      redetect_fraction: 0.5
      redetect_interval_frames: 10
      shi_tomasi_quality: 0.01
    tau:
      approach_fraction: 0.5
      approach_min_pxps: 3.0
      early_trim_fraction: 0.3
      early_window_s: 0.0
      feature_position: current
      min_count: 10
      trim_fraction: 0.15
    layout: reference
    node:
      undistort: false
      yaw_rate_max_age_s: 0.2
    spa:
      alpha_s: 0.4
      beta_s: 0.25
      continuous_window_s: 0.1
      enabled: true
      min_frames: 1
      settle_s: 0.05
    laws:
      c_max_s: 20.0
      c_min_s: 0.3
      c_mode: fixed
      c_single_wall_s: 2.0
      k_single_wall: 0.5
      kf: 0.2
      kf_turn: 1.3
      km: 0.1
      km_turn: 1.0
      reference_hfov_deg: 122.0
      reference_speed_mps: 0.5
      speed_max_mps: 2.0
      yaw_rate_max_radps: 1.0
    scene:
      confirm_count: 2
      corner_centre_tau_s: 4.0
      corner_turn_rad: 0.785
      obstacle_balance_s: 0.5
      obstacle_centre_tau_s: 3.5
      obstacle_confirm_count: 1
      obstacle_inner_ratio: 0.85
      opening_jump_s: 2.0
      opening_memory_s: 8.0
      turn_centre_tau_s: 6.0
      turn_imbalance_s: 1.0
      urgent_centre_tau_s: 1.0
      wall_across_ratio: 1.6
    safety:
      clock_reset_s: 1.0
      lost_timeout_s: 1.5
    obstacle:
      default_side: left
      emergency_centre_tau_s: 0.6
      enabled: true
      hold_offset: true
      k_offset: 1.0
      max_attempts: 2
      offset: fixed_yaw_rate
      offset_heading_rad: 0.8
      offset_lateral_m: 0.75
      offset_tau_delta_s: 1.0
      offset_timeout_s: 2.0
      offset_yaw_rate_radps: 1.0
      pass_s: 2.0
    recovery:
      back_off_m: 0.3
      clear_centre_tau_s: 3.5
      confirm_count: 2
      creep_m: 0.3
      creep_speed_mps: 0.12
      enabled: true
      max_attempts: 3
      progress_m: 1.0
      stop_centre_tau_s: 1.6
      track_memory: 2
      track_tolerance_fraction: 0.25
      track_tolerance_s: 0.3
      turn_rad: 0.785
      turn_rate_radps: 0.5
      wait_s: 0.5
    movers:
      clear_s: 0.3
      cooldown_s: 5.0
      enabled: false
      max_wait_s: 15.0
      min_features: 40
      rest_min_features: 2
    robot:
      speed_mps: 0.5
    ros:
      tick_hz: 10.0
      use_camera_info: true
      image_transport: raw
      publish_flow: false
      publish_taus: false
      publish_debug_image: false
      cmd_vel_stamped: false
      yaw_rate_source: imu
/**/sim:
  ros__parameters:
    world: corridor
    seed: 0
    lockstep: false
    lockstep_timeout_s: 0.5
    real_time_factor: 1.0
    cmd_timeout_s: 0.5
    on_done: stop
    publish_clock: true
    frame_id: front_camera
    cmd_vel_stamped: false
    camera:
      height_px: 480
      hfov_deg: 122.0
      k1: 0.0
      k2: 0.0
      mount_height_m: 0.3
      rate_hz: 60.0
      width_px: 752
    robot:
      effective_track_m: 0.563385
      length_m: 0.51
      max_accel_mps2: 20.0
      max_speed_mps: 2.0
      max_wheel_speed_mps: 2.0
      max_yaw_accel_radps2: 25.0
      max_yaw_rate_radps: 4.0
      model: skid-steer
      speed_mps: 0.5
      width_m: 0.43
      x_icr_m: 0.0
    sim:
      mip_filter: linear-u
      physics_hz: 100.0
      skip_unused_frames: true
      time_limit_s: 0.0
    sensor:
      gyro_bias_radps: 0.003
      gyro_noise_radps: 0.005
      profile: ideal
/**/maps:
  ros__parameters:
    maps:
      period_s: 1.0
      window_s: 5.0
      width_px: 960
      grid_cols: 24
      grid_rows: 15
      bins: 50
      max_keypoints: 5000
    layout: reference
    tau:
      approach_fraction: 0.5
      approach_min_pxps: 3.0
      early_trim_fraction: 0.3
      early_window_s: 0.0
      feature_position: current
      min_count: 10
      trim_fraction: 0.15
