# AMCL-like localizer (src/localizer), amcl's parameter names. Loaded by
# launch/localization.launch into the node's private namespace (the node runs as amcl: /amcl).
# A line left out takes amcl's default (amcl_params.cpp); the ROS-free core's defaults
# (include/coverage_nav/localizer/*.hpp, the benchmark's) are the values below.

# Frames (REP-105: map -> odom -> base_link)
global_frame_id: map          # the frame the pose is estimated in
odom_frame_id: odom           # the base's odometry frame: map->odom is what is published
base_frame_id: base_link      # the robot's frame
tf_broadcast: true            # false: only /amcl_pose, e.g. beside fake_localization
transform_tolerance: 0.1      # s, map->odom is future-dated by this much

# Particle filter
min_particles: 500            # lower bound of the KLD-adaptive count
max_particles: 5000           # upper bound; global localization starts with this many
kld_err: 0.01                 # allowed KL divergence of the particle set
kld_z: 0.99                   # upper standard-normal quantile of the KLD bound
resample_interval: 1          # filter updates per low-variance resampling
recovery_alpha_slow: 0.001    # rate of the long-term likelihood average (0 disables recovery)
recovery_alpha_fast: 0.1      # rate of the short-term likelihood average
recovery_candidates: 10       # free poses scored per injected particle (0: uniform, as amcl)
min_effective_fraction: 0.05  # adaptive tempering keeps this share of particles effective (0: off)
seed: 0                       # random seed (runs are reproducible)

# Update gating: the filter runs when odometry moved this much since the last update
update_min_d: 0.1             # m, at full speed (1 m/s) about one update per scan
update_min_a: 0.1             # rad, ... or turned this much (one scan at 1 rad/s)

# Odometry motion model (diff / skid-steer): variances per squared motion
odom_model_type: diff-corrected  # alphas are variances (amcl's default diff reads them as sigmas)
odom_alpha1: 0.02             # rad^2/rad^2, rotation noise from rotation (track slip in turns)
odom_alpha2: 0.005            # rad^2/m^2, rotation noise from translation
odom_alpha3: 0.01             # m^2/m^2, translation noise from translation
odom_alpha4: 0.005            # m^2/rad^2, translation noise from rotation

# Likelihood-field laser model
laser_model_type: likelihood_field  # the only laser model here (beam is refused, not replaced)
laser_max_beams: 60           # beams per update, spread evenly over the valid ones
laser_min_range: -1.0         # m, < 0: the scan's range_min
laser_max_range: -1.0         # m, < 0: the scan's range_max (readings at max are skipped)
laser_z_hit: 0.80             # weight of the Gaussian hit
laser_z_rand: 0.20            # weight of random readings: unmapped boxes, people, dust
laser_sigma_hit: 0.1          # m, stddev of a hit around the map's obstacle
laser_likelihood_max_dist: 2.0  # m, distance map clipped here

# Initial pose (map frame) and its covariance: launch arguments set the pose
initial_pose_x: 0.0           # m, replaced by localization.launch's initial_pose_x
initial_pose_y: 0.0           # m, ... initial_pose_y
initial_pose_a: 0.0           # rad, ... initial_pose_a
initial_cov_xx: 0.25          # m^2, (0.5 m)^2: a start pose known to half a metre
initial_cov_yy: 0.25          # m^2, ... in y too
initial_cov_aa: 0.0685        # rad^2 ((15 deg)^2)
