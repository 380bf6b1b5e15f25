# Robot and sensor defaults (DESIGN §4): a Husarion Panther-like skid-steer base with an
# Ouster OS0-like lidar. Read by coverage_nav.robot_config.load_robot_config.
footprint: [[0.40, 0.42], [-0.40, 0.42], [-0.40, -0.42], [0.40, -0.42]]  # m, polygon in base_link (0.80 x 0.84)
body_height: 0.37        # m, top of the body box above the ground (self-hits land in this box)
max_vel_x: 1.0           # m/s, forward and reverse speed limit
max_vel_theta: 1.0       # rad/s, yaw rate limit
acc_lim_x: 1.0           # m/s^2, linear acceleration limit
acc_lim_theta: 2.0       # rad/s^2, yaw acceleration limit
coverage_radius: 0.58    # m, smallest circle enclosing the footprint (r_c; coverage width 2 r_c)

lidar:
  frame_id: os_sensor
  mount: [0.0, 0.0, 0.50]  # m, os_sensor origin in base_link (x, y, z); no rotation
  profile: 32x512          # default channels x columns; one of the profiles below
  profiles: [32x512, 64x1024, 128x2048]
  rate: 10.0               # Hz, scans per second
  min_range: 0.3           # m, closer returns are dropped (range 0)
  max_range: 35.0          # m, farther returns are dropped (range 0)
  vertical_fov: [-45.0, 45.0]  # deg, lowest and highest beam elevation (uniform spacing)
