# Simulator parameters: what the simulator ADDS to the world (the noise a localizer ASSUMES
# lives in its own config). Read by coverage_nav.sim.settings.load_sim_config; the robot is
# /robot (config/robot.yaml).
rtf: 1.0                     # real-time factor of the node: 1 real time, N faster, 0 flat out
dt: 0.02                     # s, physics step of sim time: 50 Hz, five per control cycle
seed: 0                      # seed of every random draw: runs are reproducible
watchdog_timeout: 0.5        # s, the base stops when no valid /cmd_vel came for this long
wall_height: 2.0             # m, the truth map's occupied cells rise this high (above the lidar)

odometry:                    # biased and noisy as a skid-steer base's
  scale_error: 0.01          # odometry reads this fraction more distance than driven (bias)
  yaw_scale_error: 0.03      # skid-steer: reads this fraction more rotation than turned (bias)
  yaw_drift_per_m: 0.002     # rad/m, yaw drift while driving straight (track slip bias)
  trans_noise: 0.005         # m/sqrt(m), random walk of the distance per sqrt of distance driven
  yaw_noise: 0.005           # rad/sqrt(rad), random walk of the yaw per sqrt of rotation turned
  slope_slip: 0.2            # on a grade the tracks slip: distance reads this x |sin pitch| more
  side_slope_yaw_drift: 0.05  # rad/m per rad of roll: on a side slope the base creeps downhill

lidar:                       # what the Ouster adds to the true ranges
  range_noise_sigma: 0.015   # m, Gaussian range noise (1 sigma) on every return
  dust_rate: 0.002           # probability per beam of a spurious dust return
  dust_max_range: 4.0        # m, dust returns lie between min_range and this range
  self_hit_rate: 0.005       # probability a beam aimed into the body returns from it: a few a scan
