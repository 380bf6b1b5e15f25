# Point-cloud pipeline (docs/architecture.md §1, §5): cloud_filter turns the 3-D lidar cloud
# into /scan, /points_2d and /points_obstacles in base_link; virtual_boundary adds the coverage
# area's edges as walls. pointcloud_to_laserscan and costmap_2d names where the concept is the
# same. Loaded by launch/perception.launch; a test checks these equal the compiled defaults.
# From /robot (config/robot.yaml): the range band (min_range, max_range = /scan's range_min,
# range_max), the scan period (1 / lidar rate) and the body box's x/y (the footprint's bounds).
cloud_filter:                    # the node's private parameters
  target_frame: base_link        # frame of every output: what the costmaps and planners use
  transform_tolerance: 0.1       # s, wait this long for TF at the cloud's stamp (one scan period)
  max_cloud_age: 1.0             # s, older clouds (to ros::Time::now) are dropped: stale; 0: never
  debug: false                   # also publish each stage: ~debug/{valid,cropped,ground,obstacles}

  # outlier removal: a return with no neighbour at a similar range is isolated (dust, spurious)
  outlier_removal: true          # dust and spurious returns must not become obstacles
  outlier_min_neighbors: 1       # similar neighbours needed to keep a return
  outlier_range_tolerance: 0.2   # organized clouds: |range difference| allowed ...
  outlier_range_ratio: 0.05      # ... plus this fraction of the range (beams spread with range)
  outlier_radius: 0.3            # unorganized clouds: neighbourhood voxel edge
  outlier_max_range: 10.0        # unorganized clouds: farther points are kept untested (too sparse)

  # robot body, removed as a box in target_frame: the footprint's bounds in x/y, these in z
  body_min_z: -0.3               # below the wheels (the robot pitches)
  body_max_z: 0.6                # above the sensor (os_sensor is 0.5 m up): self-hits all go
  footprint_padding: 0.1         # added to the box on x and y: range noise on the body's edge

  # height band above the local ground (costmap_2d names)
  min_obstacle_height: 0.15      # lower points are ground, or too low to matter
  max_obstacle_height: 2.0       # higher points cannot touch the robot

  # local ground: RANSAC plane with slope tolerance + grid of local minima of the residual
  ground_cell_size: 0.5          # grid cell edge: a few beams per cell at mid range
  ground_grid_range: 20.0        # grid half-size; beyond it the plane alone is used
  ground_fit_range: 15.0         # cells farther away do not vote for the plane (too sparse)
  max_ground_slope: 25.0         # deg, steepest ground plane accepted (slope + robot pitch)
  ground_origin_tolerance: 0.3   # |plane height under the robot| accepted: the wheels touch it
  ground_fit_threshold: 0.1      # RANSAC inlier distance (vertical)
  ground_ransac_iterations: 40   # RANSAC draws: enough for a dominant ground plane
  ground_local_tolerance: 0.25   # largest residual still ground: a lone low far return (a rock)
  ground_max_step: 0.1           # organized clouds: two beams of a column this far apart in z ...
  ground_max_step_angle: 60.0    # deg, ... and this steep are a vertical structure, not ground

  # organized clouds: terrain-following ground per column, traced outward from the robot
  max_terrain_slope: 15.0        # deg, steeper rises are faces; /robot/max_climb_deg replaces it
  terrain_step_tolerance: 0.05   # m, rise allowed on top of the slope: range noise of two returns
  # organized clouds: drop-offs, ground the beams should have hit ahead of the last ground seen
  drop_min_depth: 0.3            # m, a beam this far below the continued ground marks an edge
  drop_max_range: 10.0           # m, beams due to hit ground farther are not judged (grazing: weak)
  drop_slope_window: 1.5         # m, ground behind the last seen that gives the slope continued

  voxel_size: 0.05               # VoxelGrid edge (nearest kept) and /points_2d grid: a costmap cell

  # /scan geometry (pointcloud_to_laserscan names)
  angle_min: -3.141592653589793       # rad, first bin (-pi, full digits: the seam keeps its points)
  angle_max: 3.141592653589793        # rad, last angle covered (pi)
  angle_increment: 0.017453292519943295  # rad, 1 deg bins: not finer than the lidar's 512 columns
  use_inf: true                  # empty bins read +inf: free up to raytrace_range (costmaps)
  inf_epsilon: 1.0               # added to range_max for empty bins when use_inf is false

virtual_boundary:                # the node's private parameters
  global_frame: map              # frame of a /coverage_area that names none
  transform_tolerance: 0.2       # s, largest stamp-to-TF gap; beyond it nothing is published
  virtual_point_spacing: 0.05    # between virtual points along an edge: one per costmap cell
  wall_offset: 0.0               # walls this far beyond the edge: 0 keeps the robot inside
