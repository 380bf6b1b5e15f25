# Point-cloud pipeline (DESIGN §1): cloud_filter turns the 3-D lidar cloud into /scan,
# /points_2d and /points_obstacles in base_link; virtual_boundary adds the coverage area's
# edges as walls. Names follow pointcloud_to_laserscan and costmap_2d where the concept is
# the same. Loaded by launch/perception.launch; a test checks these equal the code defaults.
cloud_filter:
  target_frame: base_link        # frame of every output (TF target at the cloud's stamp)
  transform_tolerance: 0.1       # s, how long to wait for TF at the cloud's stamp
  max_cloud_age: 1.0             # s, clouds older than this (against ros::Time::now) are dropped; 0: never
  debug: false                   # also publish each stage's cloud on ~debug/{valid,cropped,ground,obstacles}

  # The range band (min_range, max_range; /scan's range_min, range_max), the scan period and
  # the body box's x/y (the footprint's bounds) come from the robot description on /robot.

  # outlier removal: a return with no neighbour at a similar range is isolated (dust, spurious)
  outlier_removal: true          # on/off
  outlier_min_neighbors: 1       # 1, similar neighbours needed to keep a return
  outlier_range_tolerance: 0.2   # m, organized clouds: |range difference| allowed ...
  outlier_range_ratio: 0.05      # 1, ... plus this fraction of the range
  outlier_radius: 0.3            # m, unorganized clouds: neighbourhood voxel edge
  outlier_max_range: 10.0        # m, unorganized clouds: farther points are kept untested

  # robot body, removed as a box in target_frame: the footprint's bounds in x/y, these in z
  body_min_z: -0.3               # m, below the wheels
  body_max_z: 0.6                # m, above the sensor (os_sensor is 0.5 m up)
  footprint_padding: 0.1         # m, added to the box on x and y

  # height band above the local ground (costmap_2d names)
  min_obstacle_height: 0.15      # m, lower points are ground (or too low to matter)
  max_obstacle_height: 2.0       # m, higher points cannot touch the robot

  # local ground: RANSAC plane with slope tolerance + grid of local minima of the residual
  ground_cell_size: 0.5          # m, grid cell edge
  ground_grid_range: 20.0        # m, grid half-size; beyond it the plane alone is used
  ground_fit_range: 15.0         # m, cells farther away do not vote for the plane
  max_ground_slope: 25.0         # deg, steepest ground plane accepted (slope + robot pitch)
  ground_origin_tolerance: 0.3   # m, |plane height under the robot| accepted (the wheels touch the ground)
  ground_fit_threshold: 0.1      # m, RANSAC inlier distance (vertical)
  ground_ransac_iterations: 40   # 1, RANSAC draws
  ground_local_tolerance: 0.25   # m, largest residual to the plane still taken as ground (so a lone far
                                 #    return this low, with no beam above it, reads as ground: small far rocks)
  ground_max_step: 0.1           # m, organized clouds: two beams of a column more than this apart in z ...
  ground_max_step_angle: 60.0    # deg, ... and steeper than this are a vertical structure, not ground

  voxel_size: 0.05               # m, VoxelGrid cube edge (nearest point kept) and 2-D grid of /points_2d

  # /scan geometry (pointcloud_to_laserscan names)
  angle_min: -3.141592653589793       # rad, first bin's angle (-pi: full digits, or the seam loses points)
  angle_max: 3.141592653589793        # rad, last angle covered (pi)
  angle_increment: 0.017453292519943295  # rad, bin width (1 deg, not finer than the lidar's 512 columns)
  use_inf: true                  # empty bins read +inf (false: range_max + inf_epsilon)
  inf_epsilon: 1.0               # m, added to range_max for empty bins when use_inf is false

virtual_boundary:
  global_frame: map              # frame of a /coverage_area that names none
  transform_tolerance: 0.2       # s, largest gap between the input's stamp and the TF used; else nothing is published
  virtual_point_spacing: 0.05    # m, between virtual points along an edge in /points_2d_bounded
  wall_offset: 0.0              # m, /scan_bounded's walls this far beyond the edge. The local costmap is in odom, where the area's edge falls anywhere in a cell, and the cell holding it is marked, up to 5 cm inside the area: at 0.0 the robot stalled beside the walls 12 times in 10 simple runs (8 s + Unstick each); at 0.025, 0 in 3, but a clean-clone CI run of circuit went 0.119 m outside (bound 0.1), as one obstacle run of six (0.107) the session before
