# Simulator parameters (what the simulator ADDS to the world; the noise a localizer
# ASSUMES lives in its own config). Read by coverage_nav.sim.settings.load_sim_config.
rtf: 1.0                     # 1, real-time factor of the ROS node: 1 real time, N faster, 0 as fast as possible
dt: 0.02                     # s, physics step of sim time
seed: 0                      # 1, seed of every random draw (odometry, lidar noise, dust, self-hits)
watchdog_timeout: 0.5        # s, the base stops when no valid /cmd_vel came for this long
wall_height: 2.0             # m, height the truth map's occupied cells are extruded to

odometry:
  scale_error: 0.01          # 1, odometry reads this fraction more distance than driven (bias)
  yaw_scale_error: 0.03      # 1, skid-steer: odometry reads this fraction more rotation than turned (bias)
  yaw_drift_per_m: 0.002     # rad/m, yaw drift while driving straight (track slip bias)
  trans_noise: 0.005         # m/sqrt(m), random walk of the distance per sqrt of distance driven
  yaw_noise: 0.005           # rad/sqrt(rad), random walk of the yaw per sqrt of rotation turned

lidar:
  range_noise_sigma: 0.015   # m, Gaussian range noise (1 sigma)
  dust_rate: 0.002           # 1, probability per beam of a spurious dust return
  dust_max_range: 4.0        # m, dust returns lie between min_range and this range
  self_hit_rate: 0.005       # 1, probability that a beam aimed into the robot's body returns from it (a few per scan)
