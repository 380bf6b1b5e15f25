# The robot description (docs/architecture.md §4): a Husarion Panther-like skid-steer base with
# an Ouster OS0-like lidar. The only file that holds the robot's physical facts: launch/robot.launch
# loads it onto /robot, where every node reads it (coverage_nav.robot_config in Python,
# coverage_nav/robot_params.h in C++); half sizes and circumradius are derived from the footprint.
footprint: [[0.40, 0.42], [-0.40, 0.42], [-0.40, -0.42], [0.40, -0.42]]  # m, base_link, 0.80 x 0.84
body_height: 0.37        # m, top of the body above the ground: self-hits land below it
max_vel_x: 1.0           # m/s, forward and reverse speed limit of the base
max_vel_theta: 1.0       # rad/s, yaw rate limit of the base
acc_lim_x: 1.0           # m/s^2, linear acceleration limit (the base brakes at it too)
acc_lim_theta: 2.0       # rad/s^2, yaw acceleration limit
coverage_radius: 0.58    # m, r_c: the footprint's enclosing circle covers; width 2 r_c
max_climb_deg: 20.0      # deg, steepest grade the tracks climb; a steeper face stalls the base
full_speed_grade_deg: 6.0  # deg, max_vel_x holds up to this grade; steeper: motor power limits it
tip_over_pitch_deg: 30.0  # deg, pitch past which the base tips over (nose or tail): the run fails
tip_over_roll_deg: 25.0  # deg, roll past which it rolls over (side slopes rate lower than grades)

lidar:                     # the Ouster OS0-like sensor on top
  frame_id: os_sensor      # TF frame of the cloud (REP-105 child of base_link)
  mount: [0.0, 0.0, 0.50]  # m, os_sensor origin in base_link (x, y, z); no rotation
  profile: 32x512          # channels x columns by default: the cheapest profile to filter
  profiles: [32x512, 64x1024, 128x2048]  # the modes the sim and filter accept (denser: costlier)
  rate: 10.0               # Hz, scans per second
  min_range: 0.3           # m, nearer returns are not measured (range 0)
  max_range: 35.0          # m, farther returns are not measured (range 0)
  vertical_fov: [-45.0, 45.0]  # deg, lowest and highest beam elevation (uniform spacing)
