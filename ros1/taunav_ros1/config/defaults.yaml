# Private parameters of the taunav ROS 1 nodes, with their defaults (the launch file loads this;
# copy it, edit, and pass config:=your.yaml). Keys are the ROS 2 nodes' parameter names with "/"
# for "." (spa.alpha_s -> spa/alpha_s, ros.tick_hz -> ros/tick_hz); a commented key is unset by
# default (the mode's default).
# Generated from the code: python -m taunav.ros.ros1.nodes --defaults (a test checks they agree).
taunav_flow:
  perception:
    detector: orb  # ORB (default, thesis), FAST or SHI_TOMASI.
    exposure_compensation: true  # TRACKED: before LK, scale each frame to the previous frame's mean gray level, so that an auto-exposure change between the two (a global gain) is not read as motion. LK assumes constant brightness; an 8 % gain step biases the flow of every edge.
    fast_threshold: 20  # FAST (and ORB's internal FAST) intensity threshold. Range: [1, 254].
    fb_check: local  # TRACKED: kind of forward-backward check (FbCheck).
    fb_threshold_px: 0.5  # TRACKED: largest forward-backward error kept. Range: > 0.
    flow_significance: 3.0  # TRACKED: drop a feature whose displacement from the previous frame is less than this many standard deviations of LK's error at its window (from the noise sigma and the window's texture: NOISE_FLOW_STD x sigma / sqrt(min eigenvalue)). Such a displacement cannot tell a far point from a still one, and the noise only adds to its length, so its tau would read too small: the phantom centre taus of a far view. 0 = off. Default 3 (a still feature passes in 1.1 % of frames). Range: [0, 1000].
    flow_span_s: 0.1  # TRACKED: report each feature's mean velocity over up to this many seconds of its track (since the view last changed how it moves), not its displacement from the previous frame alone. Image noise moves the position LK finds for a feature by a fraction of a pixel on each frame; over a span of k frames the true displacement grows k-fold and that error hardly at all, so a slowly moving feature (the far centre, an object a few metres ahead) stands out of the noise and its tau is no longer shortened by it. The span restarts for every track when the flow of the tracks as a whole changes by more than the noise (a turn starts or ends, the robot stops): the mean is only of one steady motion, such as a Sense-Perceive-Act sense phase. The mean velocity belongs to the middle of the span, so a tau read from it is about the span late. Not with derotation=imu: the rotational flow it removes is that at a feature's current position, not the mean along its span. 0 = one frame, as the thesis. Default 0.1 s (6 frames at 60 Hz). Range: [0, 1000].
    # lk_epsilon_px:  # None = 0.03 in both modes (the reference's value). Range: > 0.
    # lk_max_iterations:  # None = 10 in both modes (the reference's value). Range: [1, 10000].
    # lk_max_level:  # OpenCV maxLevel; None = 3 in both modes (the reference's value). Range: [0, 10].
    lk_min_eig_threshold: 0.0001  # OpenCV minEigThreshold: LK gives up on a feature whose window has too little texture (OpenCV's default 1e-4). Range: > 0.
    # lk_window_px:  # LK window side; None = the mode's default (thesis 15, tracked 9). Range: [3, 255].
    max_features: [250, 150, 250]  # Feature budget per vertical strip, left to right; its length is the number of equal-width strips. Default (250, 150, 250), thesis fig. 5.1. Range: >= 1 each.
    min_distance_px: 5  # TRACKED: new features keep at least this Chebyshev distance from existing tracks; SHI_TOMASI also uses it as minDistance between corners. Range: [0, 1000].
    mode: tracked  # THESIS (re-detect every frame) or TRACKED (keep tracks; default).
    noise_eig_factor: 3.0  # TRACKED: LK drops a feature whose window's texture is not clearly above the noise's: minEigThreshold is raised to this factor times the smallest eigenvalue a window of pure noise gives (NOISE_MIN_EIG_PER_GRAY2 x sigma^2; its 99th percentile is 2x that). Such windows are corners the detector found in the noise of a uniform surface, and their random flow gives small, phantom taus. 0 = off. Default 3. Range: [0, 1000].
    noise_fast_factor: 6.0  # TRACKED, ORB and FAST: the detector's intensity threshold is raised to at least this factor times the noise sigma, so that it does not spend its budget on noise corners LK would drop. 0 = off. Default 6. Range: [0, 1000].
    # noise_std_gray:  # The camera's pixel noise, standard deviation in gray levels; None (default) = measured on every frame (:func:`~taunav.perception.noise. estimate_noise_std`). It sets the two noise floors below. Range: [0, 1000].
    orb_levels: 8  # ORB: pyramid levels of the detector (OpenCV nlevels); default 8, OpenCV's and the reference's value. Fewer levels detect faster and find fewer coarse-scale features. Range: [1, 16].
    redetect_fraction: 0.5  # TRACKED: re-detect a strip when it holds fewer tracks than this fraction of its budget; in (0, 1]. Range: (0, 1].
    redetect_interval_frames: 10  # TRACKED: a strip below redetect_fraction of its budget that still holds at least redetect_fraction of the tracks its last detection left it with (the texture there cannot fill the budget) is topped up only every this many frames; 1 = on every frame it is low. Sparse textures (the thesis's p = 0.05 walls) keep every strip below half its budget, and detecting there on every frame costs a full detector pass for a handful of new features. Range: [1, 1000000].
    shi_tomasi_quality: 0.01  # SHI_TOMASI qualityLevel. Range: (0, 1).
  ros:
    image_transport: raw  # raw (sensor_msgs/Image) or compressed (CompressedImage on <image topic>/compressed). Read at start.
taunav_tau:
  layout: reference  # Region layout preset.
  node:
    undistort: false  # Undistort feature positions with the camera's distortion coefficients (CameraInfo d or the calibration YAML) before tau (tau_computation, combined).
    yaw_rate_max_age_s: 0.2  # With perception.derotation = imu, the oldest yaw-rate sample a frame may use, seconds after the sample's stamp: a frame whose interval holds no sample takes the latest one (an odometry slower than the camera) if it is at most this old; otherwise, or before any, the frame is used without derotation and the node warns (tau_computation, combined). Range: > 0.
  perception:
    derotation: none  # NONE (default) or IMU: remove the rotational flow predicted from the measured yaw rate and the camera intrinsics from each feature's flow before tau (Derotation; the Tau stage applies it, the tracker ignores it).
  ros:
    use_camera_info: true  # Take the principal point (tau, combined) and the field of view the controller's gains are scaled for (controller, combined) from sensor_msgs/CameraInfo when published.
    yaw_rate_source: imu  # With perception.derotation = imu, where the yaw rate comes from: imu (sensor_msgs/Imu angular_velocity.z on /imu/data, mounted z up) or odom (nav_msgs/Odometry twist.twist.angular.z on /odom); topics remappable. Subscribed only while derotation is imu. Read at start.
  tau:
    approach_fraction: 0.5  # The inward component must also be at least this fraction of the flow's magnitude (0.5: within 60 degrees of pointing straight at the principal point), so that a sideways flow (rotation, noise along a wall) is not read as an approach. Range: [0, 1].
    approach_min_pxps: 3.0  # A feature counts as approaching the focus of expansion (something moving on its own: static surfaces seen while driving straight flow away from it, eq. 3.7's tau > 0) when the component of its flow towards the principal point is at least this, px/s, and at least approach_fraction of its flow. Per region, in FrameSamples.approaching and TauValues' approaching; the controller's movers.* acts on them. The default is above the tracking noise of a 188-px-wide image at 30 Hz (docs/control.md, "Moving objects"). Range: (0, 1000000].
    early_trim_fraction: 0.3  # Trim fraction of the early samples. Range: [0, 0.5).
    early_window_s: 0.0  # Samples whose frame stamp lies less than this after the first frame of the window are trimmed with early_trim_fraction instead (thesis 5.2: taus at the start of the sense phase still carry rotation). 0 disables it. >= 0. Range: >= 0.
    feature_position: current  # Where each feature's p is measured: CURRENT (thesis) or PREVIOUS frame (see FeaturePosition).
    min_count: 10  # A region needs at least this many samples left after trimming, else its tau is missing (NaN). Range: >= 1.
    trim_fraction: 0.15  # Fraction of the sorted samples dropped at each end: int(f * n) values at the low and at the high end (Listing 5.1). Range: [0, 0.5).
taunav_controller:
  laws:
    c_max_s: 20.0  # Upper clamp of a TAU_AT_SWITCH set-point, seconds, >= c_min_s. Range: (0, 1000].
    c_min_s: 0.3  # Lower clamp of a TAU_AT_SWITCH set-point, seconds. Range: (0, 1000].
    c_mode: fixed  # FIXED (c = c_single_wall_s, the thesis's choice) or TAU_AT_SWITCH (c = tau(t0) when the Single Wall law takes over, thesis 7.3).
    c_single_wall_s: 2.0  # Single Wall set-point c, seconds, when c_mode is FIXED. The default 2.0 s is about 1.35 m from the wall through the far region of the default 122 degree camera at 0.5 m/s (tau ~ 0.74 d / v). Range: (0, 1000].
    k_single_wall: 0.5  # Single Wall gain k of eqs. 7.3 / 7.6. Tuned in the simulator with c_single_wall_s: k = 0.5 with c = 2.0 s succeeded in 10 of 10 episodes of single-wall and lab-single-wall (seeds 0-4, 376x240) with a minimum clearance of 0.51 m, where k = 1.0 with c = 1.5 s succeeded in 7 of 10 and touched the wall: with the SPA delay a high gain turns one noisy far tau into a swing into the wall, so the linear no-oscillation bound below is optimistic here. Range: [0, 100].
    kf: 0.2  # Tau Balancing gain of the outer pair (far_left - far_right), eq. 6.4. Range: [0, 100].
    kf_turn: 1.3  # Turn gain k'f of the outer pair, ch. 8.2 (k'f > kf balances faster). Range: [0, 100].
    km: 0.1  # Tau Balancing gain of the inner pair (left - right), eq. 6.4. Range: [0, 100].
    km_turn: 1.0  # Turn gain of the inner pair, used only when the outer pair is missing. Range: [0, 100].
    reference_hfov_deg: 122.0  # Horizontal field of view the gains and the side-tau thresholds are given for, degrees (the MYNT S1030's, thesis table 9.1); 0 = use them as given with any camera. A side region sees a wall at d metres beside the path at tau = d / (v tan(theta)), and with the region a fixed share of the image tan(theta) scales with tan(hfov / 2): a 64 degree camera reads 2.9 times the taus of the 122 degree one for the same wall, so the same gains are 2.9 times as strong (the corridor law limit-cycled at +-1 rad/s). at_camera scales kf, km, kf_turn, km_turn, k_single_wall and the obstacle offset's gain by tan(hfov / 2) / tan(reference_hfov_deg / 2), and divides the Single Wall set-point, the side-imbalance thresholds and the obstacle offset's set-point change by it. Range: [0, 180).
    reference_speed_mps: 0.5  # Speed the gains, the yaw-rate saturation and the set-point are given for, m/s; 0 = use them as given at any speed. At a commanded speed v, at_speed multiplies kf, km, kf_turn, km_turn, k_single_wall, yaw_rate_max_radps (and the obstacle offset's rate and gain) by v / v_ref and divides c_single_wall_s and the scene's imbalance thresholds by it. Why linear in v: a tau difference is a distance difference over v, so u = k (tau_a - tau_b) turns k / v per metre of imbalance; with alpha and beta fixed in seconds, the heading correction each Sense-Perceive-Act cycle makes for a given heading error is then the same at every speed, and so are the turning radius at saturation (0.5 m) and the Single Wall distance. Without it the default gains limit-cycled at 0.3 m/s (saturated +-1 rad/s on alternate cycles) and turned too late at 1 m/s. Range: [0, 10].
    speed_max_mps: 2.0  # Forward speed saturation, m/s (Jackal: 2 m/s). Range: [0, 10].
    yaw_rate_max_radps: 1.0  # Yaw rate saturation, rad/s (reference: 1 rad/s). Range: (0, 100].
  layout: reference  # Region layout preset.
  movers:
    clear_s: 0.3  # Frames without the object coming (fewer than rest_min_features) for this long end the wait, seconds: the robot starts a fresh sense phase (one that sees the object coming again waits again). Range: [0, 600].
    cooldown_s: 5.0  # After a wait that ran out, seconds during which the cue is ignored (no endless waiting for something that keeps moving in front of the robot). Range: [0, 3600].
    enabled: false  # True = wait for an object moving into the path. Off by default: the cue assumes straight sense phases, and a recording whose robot turns while the controller senses (open loop, tests/ros/same_commands.py) reads the rotation as an object coming.
    max_wait_s: 15.0  # Longest wait, seconds: then the robot falls back to the normal cycle (the obstacle manoeuvre handles what is ahead) and ignores the cue for cooldown_s. Range: (0, 3600].
    min_features: 40  # Approaching features in the path regions, summed over the frames of one sense phase, at which the robot stops and waits (the YIELD mode: zero command, no safety stop, no recovery). Range: [1, 100000].
    rest_min_features: 2  # While waiting at rest (the static world then has no flow), a frame with at least this many approaching features in the path regions shows the object still coming (2: single features at the edges of an object moving away, dragged by the occlusion, do not hold the wait). Range: [1, 100000].
  obstacle:
    default_side: left  # Side to offset to when the side taus do not tell which has more room.
    emergency_centre_tau_s: 0.6  # Obstacle with a centre tau at or below this: stop, and the recovery takes over (recovery.*; latched until reset when it is off); the robot never creeps towards a surface this close, seconds. Range: [0, 1000].
    enabled: true  # False = no manoeuvre: an obstacle scene is handled by Tau Balancing alone (the thesis's behaviour), still stopping below the emergency tau.
    hold_offset: true  # Sense-Perceive-Act: hold a FIXED_YAW_RATE offset through one act phase long enough to complete the heading change (as the reference tripled its act phase), instead of interleaving sense phases; the offset is open-loop anyway.
    k_offset: 1.0  # SINGLE_WALL offset gain, rad/s per s. Range: [0, 100].
    max_attempts: 2  # Offsets tried for one obstacle before stopping. Range: [1, 100].
    offset: fixed_yaw_rate  # FIXED_YAW_RATE or SINGLE_WALL (Single Wall on the side away from the chosen one, with set-point tau(t0) + offset_tau_delta_s, so the robot moves off-centre).
    offset_heading_rad: 0.8  # Commanded heading change that ends the offset, radians. Range: (0, 6.28319].
    offset_lateral_m: 0.75  # Lateral displacement the S-curve (offset, shift, return) aims for, metres: half the object's width, half the robot's, and a margin. 0 = no shift and no return: pass right after the offset, at the offset heading. Range: [0, 100].
    offset_tau_delta_s: 1.0  # SINGLE_WALL offset: set-point increase over tau(t0), seconds. Range: (0, 1000].
    offset_timeout_s: 2.0  # Longest offset, seconds. Range: (0, 600].
    offset_yaw_rate_radps: 1.0  # Yaw rate of the offset, rad/s (also the SINGLE_WALL offset's saturation). Range: (0, 100].
    pass_s: 2.0  # Length of the pass state, seconds. Range: [0, 600].
  recovery:
    back_off_m: 0.3  # Reverse distance per attempt, metres: there is no rear camera, so the robot reverses blind, never farther than this. Range: [0, 1].
    clear_centre_tau_s: 3.5  # A creep hands back to the normal cycle only when no confirmed centre tau (scaled to the cruising speed) is at or below this, seconds, >= stop_centre_tau_s: at 3.5 s (1.75 m at 0.5 m/s), as far as the obstacle scene looks, the normal cycle has room to act. Range: [0, 1000].
    confirm_count: 2  # Centre readings (the latest and the track_memory before it) that must agree with the distance driven for the centre to count as a surface close ahead (1 = every reading counts: no plausibility test). Range: [1, 100].
    creep_m: 0.3  # Longest forward creep per attempt, metres (0 = never creep). Range: [0, 10].
    creep_speed_mps: 0.12  # Forward speed while creeping and reverse speed while backing off, m/s. Slow enough that a sense window (spa.alpha_s) moves the robot a few centimetres; taus sensed at this speed are scaled to the cruising speed before any threshold applies. Range: (0, 0.5].
    enabled: true  # False = the old behaviour: a stop holds until reset (perception lost) or for good (obstacle stopped), the robot waits for the time limit.
    max_attempts: 3  # Recoveries (wait, creep, back off, turn) tried before the controller declares the way blocked. Attempts count from the first stop until the robot has got progress_m past it. Range: [1, 100].
    progress_m: 1.0  # Displacement past the place of the first stop, along the heading the robot had there (dead-reckoned), that proves a recovery worked: the attempt count starts again from zero, metres. Driving back the way it came never counts. Range: (0, 100].
    stop_centre_tau_s: 1.6  # A surface across the path at or below this tau (scaled to the cruising speed) outside an obstacle offset stops the robot (a dead end): a centre tau confirmed by one more reading than confirm_count, or both inner taus when each is at most 1.25 times the far one beside it (a frontal wall reads about one tau everywhere), seconds (0 = no stop ahead). A creep that sees such a surface backs off. The default 1.6 s is 0.8 m at 0.5 m/s from the middle of the sense phase: the front (0.26 m ahead of the camera) stays about 0.2 m clear after one more Sense-Perceive-Act cycle of 0.33 m. (The robot never creeps when a surface was within obstacle.emergency_centre_tau_s at the stop.) Range: [0, 1000].
    track_memory: 2  # Readings before the latest that the test compares it with (2: one reading pulled off by noise does not hide a real surface). Range: [1, 10].
    track_tolerance_fraction: 0.25  # Relative tolerance of the consistency test, a fraction of the predicted distance (far readings are noisier). Range: [0, 10].
    track_tolerance_s: 0.3  # Absolute tolerance of the consistency test, seconds of tau at the speed held while sensing (0.15 m at 0.5 m/s, 0.036 m while creeping). Range: [0, 100].
    turn_rad: 0.785  # Turn in place per attempt, radians, towards the side that last looked freer (else the side of the previous turn), never beyond a right angle from the heading of the first stop: 0.785 (45 degrees) looks ahead, half left and left (or right). Range: (0, 3.14159].
    turn_rate_radps: 0.5  # Yaw rate of the turn in place, rad/s. Range: (0, 10].
    wait_s: 0.5  # Standing still after a stop before recovering, seconds. Range: [0, 600].
  robot:
    speed_mps: 0.5  # Cruising forward speed the controller commands (thesis ch. 3: 0.5 m/s), in [0, max_speed_mps]. Range: >= 0.
  ros:
    cmd_vel_stamped: false  # Publish geometry_msgs/TwistStamped instead of Twist (stamped with the node's clock, frame base_link), as Clearpath's ROS 2 Jazzy robots take on cmd_vel. Read at start.
    tick_hz: 10.0  # Rate of the safety timer of the controller and combined nodes (it stops the robot when perception stops arriving), Hz, in [1, 1000].
    use_camera_info: true  # Take the principal point (tau, combined) and the field of view the controller's gains are scaled for (controller, combined) from sensor_msgs/CameraInfo when published.
  safety:
    clock_reset_s: 1.0  # A stamp this many seconds or more before the previous one is a clock restart (replay loop, simulator reset): the controller resets and starts over. Smaller backward steps and repeated stamps are ignored. Seconds. Range: (0, 3600].
    lost_timeout_s: 1.5  # Seconds since the last perceive step that saw a usable scene (not lost) after which, once a later perceive step has failed (or, in continuous mode, a frame came without flow), the command is zero speed and the recovery takes over (recovery.*). Perception that keeps succeeding never stops the robot, however long a cycle is. Range: (0, 3600].
  scene:
    confirm_count: 2  # Consecutive perceive steps a new scene must be seen before the mode switches to it (1 = no hysteresis). A switch is immediate when the current mode's law cannot be evaluated on the new taus (its regions are missing) and when leaving lost. Range: [1, 1000].
    corner_centre_tau_s: 4.0  # Centre tau at or below which a wall across the view turns towards a remembered opening, seconds (2 m at 0.5 m/s). The turn is made in place (corner_turn_rad per act phase): turning while driving, at the saturated 0.5 m radius, cut the inner corner when started early and met the wall beyond it when started late. Range: (0, 1000].
    corner_turn_rad: 0.785  # How far one corner turn turns in place, radians, in one act phase lengthened to it at the saturated yaw rate (45 degrees at 1 rad/s: 0.79 s). The next sense phase looks along the new heading; if the wall is still across it, the next perceive step turns again. Range: (0, 3.14159].
    obstacle_balance_s: 0.5  # |imbalance| below which the sides count as balanced, seconds (reference: 0.5 s). Range: [0, 1000].
    obstacle_centre_tau_s: 3.5  # Centre tau at or below which balanced sides mean an obstacle ahead, seconds. The reference used 2 s at 1 m/s; at 0.5 m/s that is 1 m, too late to swerve round a 0.5 m object with 1 rad/s, hence 3.5 s (1.75 m) here. It may exceed turn_centre_tau_s: an obstacle needs balanced sides, a turn not. Range: (0, 1000].
    obstacle_confirm_count: 1  # The same for switching to obstacle. Lower than confirm_count by default: a late obstacle is worse than a needless swerve. Range: [1, 1000].
    obstacle_inner_ratio: 0.85  # An obstacle must look nearer than the view beside it: centre tau at most this fraction of the smaller valid inner tau. A wall across the view (the end of a bend seen before its opening) has inner taus about equal to or below the centre's, an object with room beside it larger ones: at 0.85 the 0.6 m box of central-obstacle is found (ratio about 0.8 at 1.4 m) and the end wall is not. An object wide enough to fill the inner regions too (0.9 m in a 3 m corridor) is missed; accepting a balanced inner pair instead found it but also took the noisy centre of a 2 m corridor at 1 m/s for an obstacle, and the S-curve then hit the wall. Not applied without a valid inner region; >= 1000 switches the test off. Range: (0, 1000000].
    opening_jump_s: 2.0  # Rise of a side's far-region tau over its smallest value in the last three perceive steps (or the far region lost) that counts as the side opening, seconds; scales with the speed as the imbalance thresholds do, but not with the camera: the jump is from the wall beside the robot to what lies beyond its end. Range: (0, 1000].
    opening_memory_s: 8.0  # How long a side seen to open is remembered, seconds of frame stamps at laws.reference_speed_mps (4 m at 0.5 m/s; it scales with the speed like the imbalance thresholds, so it is a distance); 0 = no memory. A wall across the whole view turns towards the side that opened within this time (rule 6 of classify_scene; docs/control.md, "Corners seen as a wall"): a bend sharper than the camera's view shows no opening at its corner, only the wall beyond it. Measured on the hard-geometry sweep (2.2 m bends at 105 and 120 degrees, 90 degree camera): 0 of 24 without, 24 of 24 with. Range: [0, 1000].
    turn_centre_tau_s: 6.0  # Centre tau at or below which a turn can be declared, seconds. The reference's 3 s ("of the order of some seconds", ch. 8.2) at its 1 m/s is 3 m of corridor left; at taunav's 0.5 m/s that is 6 s. Measured (docs/scenes.md): the centre tau is an unbiased time to the wall ahead, and at 3 s no geometric turn of the ideal runs was classified as one (macro recall 0.61; 0.90 at 6 s), and under a covered half image the turn came too late to make. Range: (0, 1000].
    turn_imbalance_s: 1.0  # Smallest |imbalance| that makes a small centre tau a turn, seconds, >= obstacle_balance_s. Range: [0, 1000].
    urgent_centre_tau_s: 1.0  # A turn or obstacle with a centre tau at or below this is adopted at once, skipping the hysteresis, seconds. Range: [0, 1000].
    wall_across_ratio: 1.6  # A view is a wall across the path when every valid side region's tau is within this factor of the centre's, either way (a facing surface has one tau everywhere; a bend's outer wall seen obliquely read 1.3 x the centre in the 120 degree bend). Range: (1, 1000].
  spa:
    alpha_s: 0.4  # Sense phase length alpha, seconds (thesis 3.2.1: 0.4 s; alpha/beta ~ 1.5 worked best). The robot drives straight while taus are pooled. Range: (0, 60].
    beta_s: 0.25  # Act phase length beta, seconds (thesis: 0.25 s). The action chosen at the perceive step is held for this long. Range: (0, 60].
    continuous_window_s: 0.1  # Continuous mode: length of the sliding window of flow fields pooled for each frame's perception, seconds. Range: (0, 60].
    enabled: true  # True = Sense-Perceive-Act; False = continuous mode (perceive every frame on a sliding window and act at once), for comparison.
    min_frames: 1  # Fewest pooled flow fields for a perceive step to trust its taus; fewer and every region counts as missing. Range: [1, 100000].
    settle_s: 0.05  # Seconds at the start of each sense phase whose flow is not pooled, < alpha_s: residual rotation after the act phase corrupts the first taus (5.2). A frame whose flow interval reaches back into the act phase is never pooled. Default 0.05 s: a robot limited to 25 rad/s^2 (robot.max_yaw_accel_radps2) still turns for 0.04 s after a 1 rad/s act phase, and a frame exposed while it turns is blurred too. Its flow (100 px/s of rotation at the centre of the default camera after a 0.7 rad/s act phase) read as centre taus of 0.07-0.7 s; under image noise, with the far view's own flow within the noise, those were all the centre had, and bridge turned off its path at phantom obstacles. 0 = pool from the first field inside the sense phase, as before. Range: [0, 60].
  tau:
    approach_fraction: 0.5  # The inward component must also be at least this fraction of the flow's magnitude (0.5: within 60 degrees of pointing straight at the principal point), so that a sideways flow (rotation, noise along a wall) is not read as an approach. Range: [0, 1].
    approach_min_pxps: 3.0  # A feature counts as approaching the focus of expansion (something moving on its own: static surfaces seen while driving straight flow away from it, eq. 3.7's tau > 0) when the component of its flow towards the principal point is at least this, px/s, and at least approach_fraction of its flow. Per region, in FrameSamples.approaching and TauValues' approaching; the controller's movers.* acts on them. The default is above the tracking noise of a 188-px-wide image at 30 Hz (docs/control.md, "Moving objects"). Range: (0, 1000000].
    early_trim_fraction: 0.3  # Trim fraction of the early samples. Range: [0, 0.5).
    early_window_s: 0.0  # Samples whose frame stamp lies less than this after the first frame of the window are trimmed with early_trim_fraction instead (thesis 5.2: taus at the start of the sense phase still carry rotation). 0 disables it. >= 0. Range: >= 0.
    feature_position: current  # Where each feature's p is measured: CURRENT (thesis) or PREVIOUS frame (see FeaturePosition).
    min_count: 10  # A region needs at least this many samples left after trimming, else its tau is missing (NaN). Range: >= 1.
    trim_fraction: 0.15  # Fraction of the sorted samples dropped at each end: int(f * n) values at the low and at the high end (Listing 5.1). Range: [0, 0.5).
taunav_combined:
  laws:
    c_max_s: 20.0  # Upper clamp of a TAU_AT_SWITCH set-point, seconds, >= c_min_s. Range: (0, 1000].
    c_min_s: 0.3  # Lower clamp of a TAU_AT_SWITCH set-point, seconds. Range: (0, 1000].
    c_mode: fixed  # FIXED (c = c_single_wall_s, the thesis's choice) or TAU_AT_SWITCH (c = tau(t0) when the Single Wall law takes over, thesis 7.3).
    c_single_wall_s: 2.0  # Single Wall set-point c, seconds, when c_mode is FIXED. The default 2.0 s is about 1.35 m from the wall through the far region of the default 122 degree camera at 0.5 m/s (tau ~ 0.74 d / v). Range: (0, 1000].
    k_single_wall: 0.5  # Single Wall gain k of eqs. 7.3 / 7.6. Tuned in the simulator with c_single_wall_s: k = 0.5 with c = 2.0 s succeeded in 10 of 10 episodes of single-wall and lab-single-wall (seeds 0-4, 376x240) with a minimum clearance of 0.51 m, where k = 1.0 with c = 1.5 s succeeded in 7 of 10 and touched the wall: with the SPA delay a high gain turns one noisy far tau into a swing into the wall, so the linear no-oscillation bound below is optimistic here. Range: [0, 100].
    kf: 0.2  # Tau Balancing gain of the outer pair (far_left - far_right), eq. 6.4. Range: [0, 100].
    kf_turn: 1.3  # Turn gain k'f of the outer pair, ch. 8.2 (k'f > kf balances faster). Range: [0, 100].
    km: 0.1  # Tau Balancing gain of the inner pair (left - right), eq. 6.4. Range: [0, 100].
    km_turn: 1.0  # Turn gain of the inner pair, used only when the outer pair is missing. Range: [0, 100].
    reference_hfov_deg: 122.0  # Horizontal field of view the gains and the side-tau thresholds are given for, degrees (the MYNT S1030's, thesis table 9.1); 0 = use them as given with any camera. A side region sees a wall at d metres beside the path at tau = d / (v tan(theta)), and with the region a fixed share of the image tan(theta) scales with tan(hfov / 2): a 64 degree camera reads 2.9 times the taus of the 122 degree one for the same wall, so the same gains are 2.9 times as strong (the corridor law limit-cycled at +-1 rad/s). at_camera scales kf, km, kf_turn, km_turn, k_single_wall and the obstacle offset's gain by tan(hfov / 2) / tan(reference_hfov_deg / 2), and divides the Single Wall set-point, the side-imbalance thresholds and the obstacle offset's set-point change by it. Range: [0, 180).
    reference_speed_mps: 0.5  # Speed the gains, the yaw-rate saturation and the set-point are given for, m/s; 0 = use them as given at any speed. At a commanded speed v, at_speed multiplies kf, km, kf_turn, km_turn, k_single_wall, yaw_rate_max_radps (and the obstacle offset's rate and gain) by v / v_ref and divides c_single_wall_s and the scene's imbalance thresholds by it. Why linear in v: a tau difference is a distance difference over v, so u = k (tau_a - tau_b) turns k / v per metre of imbalance; with alpha and beta fixed in seconds, the heading correction each Sense-Perceive-Act cycle makes for a given heading error is then the same at every speed, and so are the turning radius at saturation (0.5 m) and the Single Wall distance. Without it the default gains limit-cycled at 0.3 m/s (saturated +-1 rad/s on alternate cycles) and turned too late at 1 m/s. Range: [0, 10].
    speed_max_mps: 2.0  # Forward speed saturation, m/s (Jackal: 2 m/s). Range: [0, 10].
    yaw_rate_max_radps: 1.0  # Yaw rate saturation, rad/s (reference: 1 rad/s). Range: (0, 100].
  layout: reference  # Region layout preset.
  movers:
    clear_s: 0.3  # Frames without the object coming (fewer than rest_min_features) for this long end the wait, seconds: the robot starts a fresh sense phase (one that sees the object coming again waits again). Range: [0, 600].
    cooldown_s: 5.0  # After a wait that ran out, seconds during which the cue is ignored (no endless waiting for something that keeps moving in front of the robot). Range: [0, 3600].
    enabled: false  # True = wait for an object moving into the path. Off by default: the cue assumes straight sense phases, and a recording whose robot turns while the controller senses (open loop, tests/ros/same_commands.py) reads the rotation as an object coming.
    max_wait_s: 15.0  # Longest wait, seconds: then the robot falls back to the normal cycle (the obstacle manoeuvre handles what is ahead) and ignores the cue for cooldown_s. Range: (0, 3600].
    min_features: 40  # Approaching features in the path regions, summed over the frames of one sense phase, at which the robot stops and waits (the YIELD mode: zero command, no safety stop, no recovery). Range: [1, 100000].
    rest_min_features: 2  # While waiting at rest (the static world then has no flow), a frame with at least this many approaching features in the path regions shows the object still coming (2: single features at the edges of an object moving away, dragged by the occlusion, do not hold the wait). Range: [1, 100000].
  node:
    undistort: false  # Undistort feature positions with the camera's distortion coefficients (CameraInfo d or the calibration YAML) before tau (tau_computation, combined).
    yaw_rate_max_age_s: 0.2  # With perception.derotation = imu, the oldest yaw-rate sample a frame may use, seconds after the sample's stamp: a frame whose interval holds no sample takes the latest one (an odometry slower than the camera) if it is at most this old; otherwise, or before any, the frame is used without derotation and the node warns (tau_computation, combined). Range: > 0.
  obstacle:
    default_side: left  # Side to offset to when the side taus do not tell which has more room.
    emergency_centre_tau_s: 0.6  # Obstacle with a centre tau at or below this: stop, and the recovery takes over (recovery.*; latched until reset when it is off); the robot never creeps towards a surface this close, seconds. Range: [0, 1000].
    enabled: true  # False = no manoeuvre: an obstacle scene is handled by Tau Balancing alone (the thesis's behaviour), still stopping below the emergency tau.
    hold_offset: true  # Sense-Perceive-Act: hold a FIXED_YAW_RATE offset through one act phase long enough to complete the heading change (as the reference tripled its act phase), instead of interleaving sense phases; the offset is open-loop anyway.
    k_offset: 1.0  # SINGLE_WALL offset gain, rad/s per s. Range: [0, 100].
    max_attempts: 2  # Offsets tried for one obstacle before stopping. Range: [1, 100].
    offset: fixed_yaw_rate  # FIXED_YAW_RATE or SINGLE_WALL (Single Wall on the side away from the chosen one, with set-point tau(t0) + offset_tau_delta_s, so the robot moves off-centre).
    offset_heading_rad: 0.8  # Commanded heading change that ends the offset, radians. Range: (0, 6.28319].
    offset_lateral_m: 0.75  # Lateral displacement the S-curve (offset, shift, return) aims for, metres: half the object's width, half the robot's, and a margin. 0 = no shift and no return: pass right after the offset, at the offset heading. Range: [0, 100].
    offset_tau_delta_s: 1.0  # SINGLE_WALL offset: set-point increase over tau(t0), seconds. Range: (0, 1000].
    offset_timeout_s: 2.0  # Longest offset, seconds. Range: (0, 600].
    offset_yaw_rate_radps: 1.0  # Yaw rate of the offset, rad/s (also the SINGLE_WALL offset's saturation). Range: (0, 100].
    pass_s: 2.0  # Length of the pass state, seconds. Range: [0, 600].
  perception:
    derotation: none  # NONE (default) or IMU: remove the rotational flow predicted from the measured yaw rate and the camera intrinsics from each feature's flow before tau (Derotation; the Tau stage applies it, the tracker ignores it).
    detector: orb  # ORB (default, thesis), FAST or SHI_TOMASI.
    exposure_compensation: true  # TRACKED: before LK, scale each frame to the previous frame's mean gray level, so that an auto-exposure change between the two (a global gain) is not read as motion. LK assumes constant brightness; an 8 % gain step biases the flow of every edge.
    fast_threshold: 20  # FAST (and ORB's internal FAST) intensity threshold. Range: [1, 254].
    fb_check: local  # TRACKED: kind of forward-backward check (FbCheck).
    fb_threshold_px: 0.5  # TRACKED: largest forward-backward error kept. Range: > 0.
    flow_significance: 3.0  # TRACKED: drop a feature whose displacement from the previous frame is less than this many standard deviations of LK's error at its window (from the noise sigma and the window's texture: NOISE_FLOW_STD x sigma / sqrt(min eigenvalue)). Such a displacement cannot tell a far point from a still one, and the noise only adds to its length, so its tau would read too small: the phantom centre taus of a far view. 0 = off. Default 3 (a still feature passes in 1.1 % of frames). Range: [0, 1000].
    flow_span_s: 0.1  # TRACKED: report each feature's mean velocity over up to this many seconds of its track (since the view last changed how it moves), not its displacement from the previous frame alone. Image noise moves the position LK finds for a feature by a fraction of a pixel on each frame; over a span of k frames the true displacement grows k-fold and that error hardly at all, so a slowly moving feature (the far centre, an object a few metres ahead) stands out of the noise and its tau is no longer shortened by it. The span restarts for every track when the flow of the tracks as a whole changes by more than the noise (a turn starts or ends, the robot stops): the mean is only of one steady motion, such as a Sense-Perceive-Act sense phase. The mean velocity belongs to the middle of the span, so a tau read from it is about the span late. Not with derotation=imu: the rotational flow it removes is that at a feature's current position, not the mean along its span. 0 = one frame, as the thesis. Default 0.1 s (6 frames at 60 Hz). Range: [0, 1000].
    # lk_epsilon_px:  # None = 0.03 in both modes (the reference's value). Range: > 0.
    # lk_max_iterations:  # None = 10 in both modes (the reference's value). Range: [1, 10000].
    # lk_max_level:  # OpenCV maxLevel; None = 3 in both modes (the reference's value). Range: [0, 10].
    lk_min_eig_threshold: 0.0001  # OpenCV minEigThreshold: LK gives up on a feature whose window has too little texture (OpenCV's default 1e-4). Range: > 0.
    # lk_window_px:  # LK window side; None = the mode's default (thesis 15, tracked 9). Range: [3, 255].
    max_features: [250, 150, 250]  # Feature budget per vertical strip, left to right; its length is the number of equal-width strips. Default (250, 150, 250), thesis fig. 5.1. Range: >= 1 each.
    min_distance_px: 5  # TRACKED: new features keep at least this Chebyshev distance from existing tracks; SHI_TOMASI also uses it as minDistance between corners. Range: [0, 1000].
    mode: tracked  # THESIS (re-detect every frame) or TRACKED (keep tracks; default).
    noise_eig_factor: 3.0  # TRACKED: LK drops a feature whose window's texture is not clearly above the noise's: minEigThreshold is raised to this factor times the smallest eigenvalue a window of pure noise gives (NOISE_MIN_EIG_PER_GRAY2 x sigma^2; its 99th percentile is 2x that). Such windows are corners the detector found in the noise of a uniform surface, and their random flow gives small, phantom taus. 0 = off. Default 3. Range: [0, 1000].
    noise_fast_factor: 6.0  # TRACKED, ORB and FAST: the detector's intensity threshold is raised to at least this factor times the noise sigma, so that it does not spend its budget on noise corners LK would drop. 0 = off. Default 6. Range: [0, 1000].
    # noise_std_gray:  # The camera's pixel noise, standard deviation in gray levels; None (default) = measured on every frame (:func:`~taunav.perception.noise. estimate_noise_std`). It sets the two noise floors below. Range: [0, 1000].
    orb_levels: 8  # ORB: pyramid levels of the detector (OpenCV nlevels); default 8, OpenCV's and the reference's value. Fewer levels detect faster and find fewer coarse-scale features. Range: [1, 16].
    redetect_fraction: 0.5  # TRACKED: re-detect a strip when it holds fewer tracks than this fraction of its budget; in (0, 1]. Range: (0, 1].
    redetect_interval_frames: 10  # TRACKED: a strip below redetect_fraction of its budget that still holds at least redetect_fraction of the tracks its last detection left it with (the texture there cannot fill the budget) is topped up only every this many frames; 1 = on every frame it is low. Sparse textures (the thesis's p = 0.05 walls) keep every strip below half its budget, and detecting there on every frame costs a full detector pass for a handful of new features. Range: [1, 1000000].
    shi_tomasi_quality: 0.01  # SHI_TOMASI qualityLevel. Range: (0, 1).
  recovery:
    back_off_m: 0.3  # Reverse distance per attempt, metres: there is no rear camera, so the robot reverses blind, never farther than this. Range: [0, 1].
    clear_centre_tau_s: 3.5  # A creep hands back to the normal cycle only when no confirmed centre tau (scaled to the cruising speed) is at or below this, seconds, >= stop_centre_tau_s: at 3.5 s (1.75 m at 0.5 m/s), as far as the obstacle scene looks, the normal cycle has room to act. Range: [0, 1000].
    confirm_count: 2  # Centre readings (the latest and the track_memory before it) that must agree with the distance driven for the centre to count as a surface close ahead (1 = every reading counts: no plausibility test). Range: [1, 100].
    creep_m: 0.3  # Longest forward creep per attempt, metres (0 = never creep). Range: [0, 10].
    creep_speed_mps: 0.12  # Forward speed while creeping and reverse speed while backing off, m/s. Slow enough that a sense window (spa.alpha_s) moves the robot a few centimetres; taus sensed at this speed are scaled to the cruising speed before any threshold applies. Range: (0, 0.5].
    enabled: true  # False = the old behaviour: a stop holds until reset (perception lost) or for good (obstacle stopped), the robot waits for the time limit.
    max_attempts: 3  # Recoveries (wait, creep, back off, turn) tried before the controller declares the way blocked. Attempts count from the first stop until the robot has got progress_m past it. Range: [1, 100].
    progress_m: 1.0  # Displacement past the place of the first stop, along the heading the robot had there (dead-reckoned), that proves a recovery worked: the attempt count starts again from zero, metres. Driving back the way it came never counts. Range: (0, 100].
    stop_centre_tau_s: 1.6  # A surface across the path at or below this tau (scaled to the cruising speed) outside an obstacle offset stops the robot (a dead end): a centre tau confirmed by one more reading than confirm_count, or both inner taus when each is at most 1.25 times the far one beside it (a frontal wall reads about one tau everywhere), seconds (0 = no stop ahead). A creep that sees such a surface backs off. The default 1.6 s is 0.8 m at 0.5 m/s from the middle of the sense phase: the front (0.26 m ahead of the camera) stays about 0.2 m clear after one more Sense-Perceive-Act cycle of 0.33 m. (The robot never creeps when a surface was within obstacle.emergency_centre_tau_s at the stop.) Range: [0, 1000].
    track_memory: 2  # Readings before the latest that the test compares it with (2: one reading pulled off by noise does not hide a real surface). Range: [1, 10].
    track_tolerance_fraction: 0.25  # Relative tolerance of the consistency test, a fraction of the predicted distance (far readings are noisier). Range: [0, 10].
    track_tolerance_s: 0.3  # Absolute tolerance of the consistency test, seconds of tau at the speed held while sensing (0.15 m at 0.5 m/s, 0.036 m while creeping). Range: [0, 100].
    turn_rad: 0.785  # Turn in place per attempt, radians, towards the side that last looked freer (else the side of the previous turn), never beyond a right angle from the heading of the first stop: 0.785 (45 degrees) looks ahead, half left and left (or right). Range: (0, 3.14159].
    turn_rate_radps: 0.5  # Yaw rate of the turn in place, rad/s. Range: (0, 10].
    wait_s: 0.5  # Standing still after a stop before recovering, seconds. Range: [0, 600].
  robot:
    speed_mps: 0.5  # Cruising forward speed the controller commands (thesis ch. 3: 0.5 m/s), in [0, max_speed_mps]. Range: >= 0.
  ros:
    cmd_vel_stamped: false  # Publish geometry_msgs/TwistStamped instead of Twist (stamped with the node's clock, frame base_link), as Clearpath's ROS 2 Jazzy robots take on cmd_vel. Read at start.
    image_transport: raw  # raw (sensor_msgs/Image) or compressed (CompressedImage on <image topic>/compressed). Read at start.
    publish_debug_image: false  # Combined node: publish annotated frames (bgr8) on the debug topic.
    publish_flow: false  # Combined node: also publish OpticalFlow.
    publish_taus: false  # Combined node: also publish the per-frame TauValues.
    tick_hz: 10.0  # Rate of the safety timer of the controller and combined nodes (it stops the robot when perception stops arriving), Hz, in [1, 1000].
    use_camera_info: true  # Take the principal point (tau, combined) and the field of view the controller's gains are scaled for (controller, combined) from sensor_msgs/CameraInfo when published.
    yaw_rate_source: imu  # With perception.derotation = imu, where the yaw rate comes from: imu (sensor_msgs/Imu angular_velocity.z on /imu/data, mounted z up) or odom (nav_msgs/Odometry twist.twist.angular.z on /odom); topics remappable. Subscribed only while derotation is imu. Read at start.
  safety:
    clock_reset_s: 1.0  # A stamp this many seconds or more before the previous one is a clock restart (replay loop, simulator reset): the controller resets and starts over. Smaller backward steps and repeated stamps are ignored. Seconds. Range: (0, 3600].
    lost_timeout_s: 1.5  # Seconds since the last perceive step that saw a usable scene (not lost) after which, once a later perceive step has failed (or, in continuous mode, a frame came without flow), the command is zero speed and the recovery takes over (recovery.*). Perception that keeps succeeding never stops the robot, however long a cycle is. Range: (0, 3600].
  scene:
    confirm_count: 2  # Consecutive perceive steps a new scene must be seen before the mode switches to it (1 = no hysteresis). A switch is immediate when the current mode's law cannot be evaluated on the new taus (its regions are missing) and when leaving lost. Range: [1, 1000].
    corner_centre_tau_s: 4.0  # Centre tau at or below which a wall across the view turns towards a remembered opening, seconds (2 m at 0.5 m/s). The turn is made in place (corner_turn_rad per act phase): turning while driving, at the saturated 0.5 m radius, cut the inner corner when started early and met the wall beyond it when started late. Range: (0, 1000].
    corner_turn_rad: 0.785  # How far one corner turn turns in place, radians, in one act phase lengthened to it at the saturated yaw rate (45 degrees at 1 rad/s: 0.79 s). The next sense phase looks along the new heading; if the wall is still across it, the next perceive step turns again. Range: (0, 3.14159].
    obstacle_balance_s: 0.5  # |imbalance| below which the sides count as balanced, seconds (reference: 0.5 s). Range: [0, 1000].
    obstacle_centre_tau_s: 3.5  # Centre tau at or below which balanced sides mean an obstacle ahead, seconds. The reference used 2 s at 1 m/s; at 0.5 m/s that is 1 m, too late to swerve round a 0.5 m object with 1 rad/s, hence 3.5 s (1.75 m) here. It may exceed turn_centre_tau_s: an obstacle needs balanced sides, a turn not. Range: (0, 1000].
    obstacle_confirm_count: 1  # The same for switching to obstacle. Lower than confirm_count by default: a late obstacle is worse than a needless swerve. Range: [1, 1000].
    obstacle_inner_ratio: 0.85  # An obstacle must look nearer than the view beside it: centre tau at most this fraction of the smaller valid inner tau. A wall across the view (the end of a bend seen before its opening) has inner taus about equal to or below the centre's, an object with room beside it larger ones: at 0.85 the 0.6 m box of central-obstacle is found (ratio about 0.8 at 1.4 m) and the end wall is not. An object wide enough to fill the inner regions too (0.9 m in a 3 m corridor) is missed; accepting a balanced inner pair instead found it but also took the noisy centre of a 2 m corridor at 1 m/s for an obstacle, and the S-curve then hit the wall. Not applied without a valid inner region; >= 1000 switches the test off. Range: (0, 1000000].
    opening_jump_s: 2.0  # Rise of a side's far-region tau over its smallest value in the last three perceive steps (or the far region lost) that counts as the side opening, seconds; scales with the speed as the imbalance thresholds do, but not with the camera: the jump is from the wall beside the robot to what lies beyond its end. Range: (0, 1000].
    opening_memory_s: 8.0  # How long a side seen to open is remembered, seconds of frame stamps at laws.reference_speed_mps (4 m at 0.5 m/s; it scales with the speed like the imbalance thresholds, so it is a distance); 0 = no memory. A wall across the whole view turns towards the side that opened within this time (rule 6 of classify_scene; docs/control.md, "Corners seen as a wall"): a bend sharper than the camera's view shows no opening at its corner, only the wall beyond it. Measured on the hard-geometry sweep (2.2 m bends at 105 and 120 degrees, 90 degree camera): 0 of 24 without, 24 of 24 with. Range: [0, 1000].
    turn_centre_tau_s: 6.0  # Centre tau at or below which a turn can be declared, seconds. The reference's 3 s ("of the order of some seconds", ch. 8.2) at its 1 m/s is 3 m of corridor left; at taunav's 0.5 m/s that is 6 s. Measured (docs/scenes.md): the centre tau is an unbiased time to the wall ahead, and at 3 s no geometric turn of the ideal runs was classified as one (macro recall 0.61; 0.90 at 6 s), and under a covered half image the turn came too late to make. Range: (0, 1000].
    turn_imbalance_s: 1.0  # Smallest |imbalance| that makes a small centre tau a turn, seconds, >= obstacle_balance_s. Range: [0, 1000].
    urgent_centre_tau_s: 1.0  # A turn or obstacle with a centre tau at or below this is adopted at once, skipping the hysteresis, seconds. Range: [0, 1000].
    wall_across_ratio: 1.6  # A view is a wall across the path when every valid side region's tau is within this factor of the centre's, either way (a facing surface has one tau everywhere; a bend's outer wall seen obliquely read 1.3 x the centre in the 120 degree bend). Range: (1, 1000].
  spa:
    alpha_s: 0.4  # Sense phase length alpha, seconds (thesis 3.2.1: 0.4 s; alpha/beta ~ 1.5 worked best). The robot drives straight while taus are pooled. Range: (0, 60].
    beta_s: 0.25  # Act phase length beta, seconds (thesis: 0.25 s). The action chosen at the perceive step is held for this long. Range: (0, 60].
    continuous_window_s: 0.1  # Continuous mode: length of the sliding window of flow fields pooled for each frame's perception, seconds. Range: (0, 60].
    enabled: true  # True = Sense-Perceive-Act; False = continuous mode (perceive every frame on a sliding window and act at once), for comparison.
    min_frames: 1  # Fewest pooled flow fields for a perceive step to trust its taus; fewer and every region counts as missing. Range: [1, 100000].
    settle_s: 0.05  # Seconds at the start of each sense phase whose flow is not pooled, < alpha_s: residual rotation after the act phase corrupts the first taus (5.2). A frame whose flow interval reaches back into the act phase is never pooled. Default 0.05 s: a robot limited to 25 rad/s^2 (robot.max_yaw_accel_radps2) still turns for 0.04 s after a 1 rad/s act phase, and a frame exposed while it turns is blurred too. Its flow (100 px/s of rotation at the centre of the default camera after a 0.7 rad/s act phase) read as centre taus of 0.07-0.7 s; under image noise, with the far view's own flow within the noise, those were all the centre had, and bridge turned off its path at phantom obstacles. 0 = pool from the first field inside the sense phase, as before. Range: [0, 60].
  tau:
    approach_fraction: 0.5  # The inward component must also be at least this fraction of the flow's magnitude (0.5: within 60 degrees of pointing straight at the principal point), so that a sideways flow (rotation, noise along a wall) is not read as an approach. Range: [0, 1].
    approach_min_pxps: 3.0  # A feature counts as approaching the focus of expansion (something moving on its own: static surfaces seen while driving straight flow away from it, eq. 3.7's tau > 0) when the component of its flow towards the principal point is at least this, px/s, and at least approach_fraction of its flow. Per region, in FrameSamples.approaching and TauValues' approaching; the controller's movers.* acts on them. The default is above the tracking noise of a 188-px-wide image at 30 Hz (docs/control.md, "Moving objects"). Range: (0, 1000000].
    early_trim_fraction: 0.3  # Trim fraction of the early samples. Range: [0, 0.5).
    early_window_s: 0.0  # Samples whose frame stamp lies less than this after the first frame of the window are trimmed with early_trim_fraction instead (thesis 5.2: taus at the start of the sense phase still carry rotation). 0 disables it. >= 0. Range: >= 0.
    feature_position: current  # Where each feature's p is measured: CURRENT (thesis) or PREVIOUS frame (see FeaturePosition).
    min_count: 10  # A region needs at least this many samples left after trimming, else its tau is missing (NaN). Range: >= 1.
    trim_fraction: 0.15  # Fraction of the sorted samples dropped at each end: int(f * n) values at the low and at the high end (Listing 5.1). Range: [0, 0.5).
taunav_sim:
  world: corridor  # Bundled world id or path to a world .yaml file.
  seed: 0  # Episode seed (start-pose noise), >= 0; the next episode after a reset uses seed + 1.
  lockstep: false  # Render the next frame as soon as a cmd_vel answered the last one (or after lockstep_timeout_s without one): a run then depends neither on the machine's speed nor on the nodes', and every frame is processed. False: real time.
  lockstep_timeout_s: 0.5  # Lock-step: longest wall-clock wait for a cmd_vel after a frame, seconds, > 0 (the first frames of the three-node pipeline get no answer: no flow).
  real_time_factor: 1.0  # Not in lock-step: simulated seconds per wall-clock second, > 0.
  cmd_timeout_s: 0.5  # Simulated seconds without a cmd_vel after which the robot stops, as a Jackal's base does when its commands stop, > 0 (inf: hold the last one).
  on_done: stop  # When an episode ends: stop (publish nothing more), or reset (the next episode, seed + 1, its clock one second after the last frame).
  publish_clock: true  # Publish each frame's stamp on /clock (for use_sim_time nodes).
  frame_id: front_camera  # Header frame of the images and camera info.
  cmd_vel_stamped: false  # Take geometry_msgs/TwistStamped on cmd_vel instead of Twist.
  camera:
    # focal_x_px:  # Override of the horizontal focal length, pixels; None derives it. Range: > 0.
    # focal_y_px:  # Override of the vertical focal length; None means equal to fx (square). Range: > 0.
    height_px: 480  # Image height, pixels (camera.height_px). Range: (1, 16385).
    hfov_deg: 122.0  # Horizontal field of view, degrees (camera.hfov_deg); not used when focal_x_px is given. Range: (0, 180).
    k1: 0.0  # Radial lens distortion, second order (OpenCV model, dimensionless): a ray at normalised pinhole radius r is imaged at r (1 + k1 r^2 + k2 r^4); 0 = none, < 0 barrel (a wide-angle lens, e.g. -0.3), > 0 pincushion. The pinhole intrinsics are then those of the calibration (fx from hfov_deg or focal_x_px), the frames are distorted, and the run's pipeline undistorts feature positions with them. The model must not fold over inside the image (a ConfigError says when it does).
    k2: 0.0  # Radial lens distortion, fourth order (OpenCV k2); 0 = none.
    mount_height_m: 0.3  # Height of the optical centre above the floor. Range: > 0.
    # principal_x_px:  # Override of the principal point's column; None means the image centre, (width_px - 1) / 2.
    # principal_y_px:  # Override of the principal point's row; None means (height_px - 1) / 2.
    rate_hz: 60.0  # Frame rate. Range: > 0.
    width_px: 752  # Image width, pixels (CLI key camera.width_px). Range: (1, 16385).
  robot:
    effective_track_m: 0.563385  # SKID_STEER: 2c of eq. B.6, maps (v, omega) to the wheel speeds v_L = v - c omega, v_R = v + c omega. Range: > 0.
    length_m: 0.51  # Footprint length along body x (Jackal-class: 0.51 m). Range: > 0.
    max_accel_mps2: 20.0  # Limit on |d speed / dt|; inf disables it. Range: > 0.
    max_speed_mps: 2.0  # Limit on |forward speed|. Range: > 0.
    max_wheel_speed_mps: 2.0  # SKID_STEER: limit on |v_L| and |v_R|. Range: > 0.
    max_yaw_accel_radps2: 25.0  # Limit on |d yaw rate / dt|; inf disables it. Range: > 0.
    max_yaw_rate_radps: 4.0  # Limit on |yaw rate|. Range: > 0.
    model: skid-steer  # Kinematic model; a string "unicycle" or "skid-steer" is accepted and converted.
    speed_mps: 0.5  # Cruising forward speed the controller commands (thesis ch. 3: 0.5 m/s), in [0, max_speed_mps]. Range: >= 0.
    width_m: 0.43  # Footprint width along body y (Jackal-class: 0.43 m). Range: > 0.
    x_icr_m: 0.0  # SKID_STEER: body-x coordinate of the instantaneous centre of rotation relative to the pose origin (the centre of mass in appendix B); the body skids laterally at v_y = -x_icr_m * omega (eq. B.7). With equal lateral friction per unit load the ICR sits under the centre of mass at low speed, hence the default 0; positive values put it ahead, so the rear swings out in a turn. Must lie within the footprint.
  sensor:
    # blur_samples:  # Renders averaged over the exposure. Profiles: 3. Range: [2, 64].
    # drop_probability:  # Probability that a frame is dropped (the last one is repeated and flagged). Profiles: 0, 0.03, 0.05. Range: [0, 1).
    # exposure_s:  # Exposure time, s, over which motion blurs the frame, at most one frame period (1 / camera.rate_hz); 0 = no blur. Profiles: 0, 1/120, 1/60. Range: >= 0.
    # gain_jitter:  # Standard deviation of the log of the per-frame exposure gain (auto exposure flicker). Profiles: 0, 0.08, 0.12. Range: >= 0.
    # gamma:  # Encoding gamma, for worlds whose gray levels are linear light: out = 255 (v / 255)^(1 / gamma); 1 = off. The bundled worlds' gray levels are already what a camera delivers, so every profile keeps 1 (docs/sensor.md). Range: [1, 4].
    gyro_bias_radps: 0.003  # The gyro's constant offset, rad/s, finite, either sign. Default 0.003, the residual bias of a MEMS gyro zeroed at start-up; 0 = none.
    gyro_noise_radps: 0.005  # The robot's gyro: standard deviation of the Gaussian noise of each reading (the mean yaw rate over a frame period), rad/s. Default 0.005, a Jackal's MEMS gyro on a moving skid-steer base, in every profile (the profiles are the camera's); 0 = a perfect gyro. Read by perception.derotation = imu. Range: >= 0.
    # noise_std_gray:  # Gaussian pixel noise, standard deviation in gray levels (0-255, before gamma). Profiles: ideal 0, indoor 5, dim 9. Range: >= 0.
    profile: ideal  # Named numbers: ideal (everything off, the renderer's frames bit for bit), indoor (an ordinary camera in a lit room) or dim (a dim room: longer exposure, more gain, more noise); docs/sensor.md lists them.
    # shading:  # Strength of a light at the camera: surfaces seen at a grazing angle or far away are darker, radiance times (1 - shading) + shading * cos(incidence) / (1 + distance / shading_falloff_m); 0 = flat. Profiles: 0, 0.5, 0.7. Range: [0, 1].
    # shading_falloff_m:  # Distance at which that light halves, metres; 0 = no falloff. Profiles: 0, 10, 6. Range: >= 0.
    # vignetting:  # Fraction of light lost in the image's farthest corner, with a cos^4-shaped fall from the principal point. Profiles: 0, 0.25, 0.4. Range: [0, 1).
  sim:
    mip_filter: linear-u  # The renderer's texture filter (MipFilter): the default linear-u blends two mip levels along the surface; nearest fetches one (a little softer, never aliasing) and renders about a third faster, for long sweeps where that matters more than texture fidelity.
    physics_hz: 100.0  # Maximum physics step rate. Range: > 0.
    skip_unused_frames: true  # Render and track only the frames the controller can use (needs_frame): in Sense-Perceive-Act mode the act phase's frames but its last are physics only. The controller then sees exactly the flow it would otherwise pool, except that the tracker starts afresh at each sense phase instead of carrying its tracks through the act phase. With a video every frame is still rendered, but only these are tracked, so the run is the same with or without camera.mp4. Ignored in continuous mode.
    time_limit_s: 0.0  # Episode time limit; 0 = the world's own. Range: >= 0.
taunav_maps:
  layout: reference  # Region layout preset.
  maps:
    bins: 50  # Logarithmic bins of the |v| and tau histograms.
    grid_cols: 24  # Cells of the density map across the image.
    grid_rows: 15  # Cells of the density map down the image.
    max_keypoints: 5000  # Most features drawn on the keypoint map (every 2^k-th of the window).
    period_s: 1.0  # Render and publish the two images at most once per this many seconds of the node's clock, in [0.1, 3600] (only while new flow arrived since the last ones).
    width_px: 960  # Width of the published images, pixels, in [320, 4096] (height: the figure's aspect ratio).
    window_s: 5.0  # The maps accumulate the flow fields of the last this many seconds (message stamps), in [0.01, 3600].
  tau:
    approach_fraction: 0.5  # The inward component must also be at least this fraction of the flow's magnitude (0.5: within 60 degrees of pointing straight at the principal point), so that a sideways flow (rotation, noise along a wall) is not read as an approach. Range: [0, 1].
    approach_min_pxps: 3.0  # A feature counts as approaching the focus of expansion (something moving on its own: static surfaces seen while driving straight flow away from it, eq. 3.7's tau > 0) when the component of its flow towards the principal point is at least this, px/s, and at least approach_fraction of its flow. Per region, in FrameSamples.approaching and TauValues' approaching; the controller's movers.* acts on them. The default is above the tracking noise of a 188-px-wide image at 30 Hz (docs/control.md, "Moving objects"). Range: (0, 1000000].
    early_trim_fraction: 0.3  # Trim fraction of the early samples. Range: [0, 0.5).
    early_window_s: 0.0  # Samples whose frame stamp lies less than this after the first frame of the window are trimmed with early_trim_fraction instead (thesis 5.2: taus at the start of the sense phase still carry rotation). 0 disables it. >= 0. Range: >= 0.
    feature_position: current  # Where each feature's p is measured: CURRENT (thesis) or PREVIOUS frame (see FeaturePosition).
    min_count: 10  # A region needs at least this many samples left after trimming, else its tau is missing (NaN). Range: >= 1.
    trim_fraction: 0.15  # Fraction of the sorted samples dropped at each end: int(f * n) values at the low and at the high end (Listing 5.1). Range: [0, 0.5).
