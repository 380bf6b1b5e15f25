# coordinator node (/coverage_mission, docs/architecture.md §5, §7). Units: m, rad, s of sim
# time unless "wall". `mission` is coverage_nav.coordinator.config.MissionConfig, grouped by
# mission stage as there; the robot's figures come from /robot (config/robot.yaml).
tick_rate: 10.0              # Hz, behaviour-tree ticks and feedback: one per navigation cycle
obstacle_topic: /move_base/global_costmap/costmap  # unmapped obstacles for the planner; "" = none
report_root: results         # reports: $ROS_HOME/results/coverage_mission-<stamp>/ unless told
record: true                 # mission.bag beside the report, for rescore_bag
localization_watch:          # LocalizationWatchConfig: abort (stopped) when the estimate spreads
  topic: /amcl_pose          # PoseWithCovarianceStamped; "": no watch (fake localization)
  max_position_std: 0.5      # largest std along any direction: beyond it lanes miss their strips
  max_yaw_std: 0.35          # rad (20 deg)
  lost_time: 3.0             # s above a bound in a row: lost (one bad update is not)

mission:                     # MissionConfig, by mission stage
  # goal defaults and servers
  algorithm: boustrophedon   # planner when a goal leaves it empty: fewest turns on open areas
  navigation: move_base      # server when a goal leaves it empty: move_base | rl
  navigation_servers: {move_base: /move_base, rl: /rl_controller}  # MoveBase action per kind
  planner_timeout: 120.0     # s (wall), a /plan_coverage call taking longer fails
  server_timeout: 10.0       # s (wall), wait this long for the navigation server

  # sub-areas: the area cut into tiles, planned and driven one by one
  subarea_size: 10.0         # tile side (a goal's 0: this): re-plans stay local and cheap
  sliver_fraction: 0.3       # tiles under this x subarea_size^2 join a neighbour (no slivers)

  # headland: each tile's piece of the area outline, driven before its lanes
  headland: true             # the edge strip is covered once, lanes need not reach it
  headland_offset: 0.53      # off the edge, as lane_offset: the coverage disc still reaches it
  headland_step: 1.0         # pose spacing along the headland
  headland_map_obstacles: true      # ring the map's obstacles inside the area too (a fountain)
  headland_obstacle_min_area: 0.25  # m^2, smaller map obstacles (speckles) get no ring

  # lanes and re-plans
  lane_offset: 0.53          # lanes this far off the edge: half width + costmap padding + 0.09
  early_plan: true           # plan a tile while its headland is driven: no standing still
  early_plan_tolerance_cells: 50   # new unmapped cells an early plan still tolerates
  max_replans: 3             # re-plans of a tile after its first plan
  min_gap_cells: 12          # smaller uncovered crumbs are not worth a re-plan
  exclude_after_failures: 2  # failed poses over a cell before it leaves the targets
  solid_extent: 3.0          # unmapped obstacles this narrow are filled (the lidar sees near faces)
  edge_obstacle_band: 0.2    # unmapped cells this near the edge are virtual-wall hits
  static_obstacle_dwell: 10.0      # s seen in a row: a static unmapped obstacle, not a passer-by
  static_obstacle_memory: 600.0    # s kept after last seen (costmap resets forget it); 0: off

  # preparing each pose before it is sent
  jog_tolerance: 0.08        # poses this close to their neighbours' line are dropped (no jogs)
  skip_new_fraction: 0.03    # a pose adding less of its disc is skipped
  transit_distance: 2.5      # a pose farther from the robot than this ...
  transit_new_fraction: 0.0  # ... is skipped when it adds less than this; 0: off (covers more)
  obstacle_clearance: 0.46   # poses driven on move this far off obstacles; 0: off
  clear_shift: 0.5           # ... at most this far; a pose needing more is blocked
  turn_clearance: 0.66       # turn-in-place poses move this far off the edge: circumradius + 0.08
  corner_turn_clearance: 0.74  # the same in an area corner (two walls); 0: turn_clearance
  approach_distance: 1.5     # a far pose in the edge band is reached via a stop off the edge
  approach_angle: 0.4        # rad, ... a near one too when its way heads into the edge this steeply
  rejoin_distance: 0.8       # a lane whose end turn moved rejoins its line this far from the turn
  rejoin_angle: 0.15         # rad, ... or farther, so the way off the line is no steeper

  # driving the poses
  drive_runs: true           # a pass pose's goal is the end of its straight run: runs at speed
  pass_distance: 0.5         # a pose on a run counts as reached this near
  line_tolerance: 0.08       # farther off a run's line: steered onto it first ...
  join_distance: 0.15        # ... its start reached this near
  corner_angle: 0.5          # rad, poses where the path turns more are driven to exactly
  u_turn_arcs: true          # lane changes as half circles without stopping, where they fit
  arc_min_width: 0.4         # lane widths driven as arcs: from this ...
  arc_max_width: 1.6         # ... to this (wider: stop and turn in place)
  arc_margin: 0.05           # the footprint along the arc, grown by this, stays clear
  arc_pull_back: 0.6         # lane ends move back at most this for an arc's room
  arc_entry: 0.15            # the arc starts this near the lane's end, the robot still moving
  arc_rate: 1.0              # rad/s, yaw rate on the arc (at most /robot/max_vel_theta)

  # failures and recovery
  pose_timeout: 60.0         # s, a pose not reached by then fails
  blocked_wait: 5.0          # s, wait before retrying a pose the navigation refused
  stall_time: 8.0            # s without motion fails the pose (recoveries took ~1 min); 0: off
  stall_distance: 0.05       # motion: at least this far ...
  stall_angle: 0.15          # rad, ... or this much turned
  retry_room: 0.10           # a retried turn pose moves this much farther off the edge
  unstick_distance: 0.65     # nearer the edge after a failure: drive straight off it; 0: off
  unstick_speed: 0.2         # m/s, that drive
  unstick_half: 0.44         # half side of the square checked ahead of it; 0: unchecked
  unstick_look: 0.15         # that square's distance ahead (or behind)
  unstick_time: 4.0          # s, at most this long

  # moving people and machines
  give_way: false            # GiveWay (give_way below); off until the tracker is proven on missions

give_way:                    # coordinator.give_way.GiveWayConfig; the robot's figures from /robot
  give_way_horizon: 4.0      # s, tracks and robot predicted this far ahead
  give_way_margin: 0.25      # added to circumradius + track radius: nearer is a threat
  give_way_clearance: 0.25   # the escape ends this far past the threat distance off the path
  give_way_turn_time: 3.0    # s, a track this near turning round is a threat either way
  give_way_speed: 0.9        # m/s, escape speed: ahead of a 1 m/s walker
  give_way_turn_speed: 1.0   # rad/s, escape turn rate (at most /robot/max_vel_theta)
  give_way_brake: 0.8        # m/s^2, never faster than stops in the room left (below acc_lim_x)
  give_way_latency: 0.3      # s, the pose a tick acts on is this old: the brake allows for it
  give_way_edge_limit: 0.0   # the footprint never leaves the area by more
  give_way_obstacle_clearance: 0.45  # the centre keeps this far from obstacles
  give_way_field_period: 1.0   # s, the costmap's obstacles are re-read this often
  give_way_max_preempts: 3   # pre-emptions of one pose; then it is skipped once the track passed
  give_way_timeout: 30.0     # s, a track waited for longer is ignored as long (unless coming at it)

moving_obstacles:            # ros.moving_obstacles' feed and perception.tracks.TrackerConfig
  topic: /points_2d          # flat obstacle points in base_link (cloud_filter)
  stale_after: 0.5           # s, older clouds give no tracks
  max_range: 15.0            # farther points are left out
  tracks_topic: ""           # people/tracks feeds the people layer; off until missions show it pays
  cell: 0.15                 # clustering grid; points in 8-connected cells join
  min_points: 3              # smaller clusters are noise
  max_extent: 3.0            # larger clusters (unmapped walls) are not tracked; a machine is 2.2
  map_clearance: 0.15        # points this near an occupied map cell are the map's
  gate: 0.6                  # a cluster farther from a track's prediction is not its
  gate_speed: 2.0            # m/s, ... plus this x the time since the track was seen
  merge_margin: 0.2          # a track predicted this near a cluster's extent is in it
  max_age: 0.6               # s, tracks unseen for longer are dropped
  min_hits: 4                # updates before a track is reported
  min_speed: 0.25            # m/s, a velocity this fast gives the track's direction
  moving_memory: 3.0         # s, still moving this long after motion last held (turning round)
  accel_noise: 3.0           # m/s^2, process noise of the constant-velocity model
  meas_noise: 0.05           # std of a cluster centroid
  init_speed_std: 1.5        # m/s, a new track's velocity uncertainty
  path_window: 4.0           # s, a track's direction is the axis of its walk over this long ...
  path_min_length: 1.0       # ... once that spreads this far (holds through a turn)
  motion_window: 1.0         # s, moving: the centroid moved over at least this long ...
  motion_max_window: 3.0     # s, ... or any span up to this (a slow machine)
  motion_distance: 0.4       # ... by this much (a box's centroid shifts <= 0.34 as faces show) ...
  motion_size_factor: 1.0    # ... and this x its cluster's radius (a static centroid wanders in it)
  motion_max_residual: 0.12  # ... about one straight walk: RMS at most this x its length ...
  motion_spread_ratio: 2.0   # ... its clusters' radii within this ratio (one body) ...
  motion_min_spread: 0.08    # ... none smaller than this (not one lidar column on a face) ...
  motion_consistency: 0.5    # ... each third of the span making this share of its step ...
  motion_max_gap: 0.5        # s, ... seen at least this often ...
  motion_max_missed: 1       # ... missing at most this many updates in a row
  static_dwell: 2.5          # s a cell is seen occupied (leaky sum): static, not a walker
  static_memory: 20.0        # s, time constant of that sum's leak
  static_fraction: 0.3       # a cluster with this share of points on static cells is static
  static_window: 100.0       # side of the per-cell evidence grid (at least the map's side + 10)
  min_radius: 0.15           # a track's radius is at least this ...
  max_radius: 1.5            # ... and at most this (a 1.1 m machine seen by its near half: ~1.3)
