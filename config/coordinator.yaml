# coordinator node (/coverage_mission). `mission:` is coverage_nav.coordinator.mission.
# MissionConfig, which declares each parameter once with its unit (test_mission_cores checks
# that the two agree); the rest are the node's own.
tick_rate: 10.0              # Hz (sim time), behaviour-tree ticks and feedback
obstacle_topic: /move_base/global_costmap/costmap  # lethal cells the map lacks go to the planner; "" = none
report_root: results         # missions write results/coverage_mission-<stamp>/ unless told otherwise
record: true                 # write mission.bag beside the report
localization_watch:          # coverage_nav.coordinator.localization.LocalizationWatchConfig: a mission aborts (robot stopped) when the localizer's estimate spreads
  topic: /amcl_pose            # PoseWithCovarianceStamped; "" = no watch (fake localization publishes none: nothing to watch)
  max_position_std: 0.5        # m, largest standard deviation along any direction
  max_yaw_std: 0.35            # rad (20 deg)
  lost_time: 3.0               # s (sim), above a bound this long in a row: lost
mission:
  algorithm: boustrophedon     # default planner when a goal leaves `algorithm` empty
  navigation: move_base        # default when a goal leaves `navigation` empty: move_base | rl
  navigation_servers: {move_base: /move_base, rl: /rl_controller}  # MoveBase action per kind
  subarea_size: 10.0           # m, about the side of the sub-area tiles: each extent cut into the nearest whole number of equal tiles (a goal's 0 means this)
  sliver_fraction: 0.3         # 1, tiles smaller than this x subarea_size^2 join a neighbour
  max_replans: 3               # re-plans per sub-area after its first plan
  blocked_wait: 5.0            # s (sim), wait before retrying a pose the navigation refused
  pose_timeout: 60.0           # s (sim), a pose not reached by then fails
  stall_time: 8.0              # s (sim), a pose whose robot neither moved stall_distance nor turned stall_angle this long fails (move_base's oscillation recoveries took ~57 s per stuck pose); 0: off
  stall_distance: 0.05         # m
  stall_angle: 0.15            # rad
  retry_room: 0.10             # m, a turn pose retried after a failure moves this much farther off the area's edges than turn_clearance (the robot had stopped too near them to turn in place)
  drive_runs: true             # a pass pose's goal is the end of its straight run (the next corner): the robot drives runs at speed
  pass_distance: 0.5           # m, a pose on a straight run counts as reached this near
  line_tolerance: 0.08         # m, a robot farther than this off the run a pass pose starts is steered onto it first (the pose is the goal, reached join_distance near)
  join_distance: 0.15          # m, that nearness
  corner_angle: 0.5            # rad, poses where the path turns more are driven to exactly
  skip_new_fraction: 0.03      # 1, a pose adding less than this of its disc is skipped
  transit_distance: 2.5        # m, a pose farther from the robot ...
  transit_new_fraction: 0.0    # 1, ... is skipped when it adds less than this (the drive there covers nothing); 0: off. 0.12 saved time on simple (4.6-6.0 sim min) but covered less (96.5 % amcl; obstacle_part 92.2 % reachable: gaps by the box skipped)
  min_gap_cells: 12            # cells, smaller uncovered crumbs are not re-planned
  exclude_after_failures: 2    # failed poses over a cell before it leaves later targets
  unstick_distance: 0.65       # m, a robot nearer the area edge after a failed pose is driven straight off it before the retry (its footprint touches the virtual wall: move_base finds no command there); 0: off
  unstick_speed: 0.2           # m/s, that drive
  unstick_half: 0.44           # m, half side of the square checked for obstacles ahead of that drive (footprint 0.80 x 0.84 + padding); 0: unchecked (it drove into circuit's fountain 3 times)
  unstick_look: 0.15           # m, how far ahead (or behind) along the drive
  unstick_time: 4.0            # s (sim), at most this long
  lane_offset: 0.53            # m, planner's robot_radius: lanes this far from the area edge (inscribed 0.42 + padding 0.02 + 0.09: a localization error, a few degrees of yaw and the local costmap's raster of a wall at an angle eat 0.06; with amcl at 0.50 the robot got stuck for good beside a wall, "the footprint at the robot already touches an obstacle")
  approach_distance: 1.5      # m, a pose nearer the edge than turn_clearance and farther than this from the robot is approached through a stop turn_clearance off the edge
  jog_tolerance: 0.08          # m, plan poses off the line of their neighbours by less are dropped (a planner's cell-sized jogs would each be a stop and two turns)
  rejoin_distance: 0.8         # m, a lane whose end turn moved off the edge goes back to the planned line this far from the turn (a lane along a wall stays on it)
  rejoin_angle: 0.15           # rad, ... or farther, so that the way off the line to the moved turn is no steeper than this (from 0.53 m off a wall the robot cannot turn more than a few degrees off it, its rear corner dips in: at 20 deg, 0.59 m before a corner's turn pose, it stood until the stall cut it, 8 times on simple)
  approach_angle: 0.4          # rad, a nearer pose at the edge gets the stop too when the way to it heads into the edge more steeply than this
  turn_clearance: 0.66         # m, poses where the robot turns in place move this far from the area edge (circumscribed 0.58 + padding + cells); 0: off
  corner_turn_clearance: 0.74  # m, the same in a corner of the area (two edges): arriving along one wall the robot stops a few cm short of the pose's offset from the other; at 0.66 it could not turn there (stalls up to 100 s); 0: as turn_clearance
  headland: true               # each sub-area first drives its piece of the area's outline, headland_offset inside it; the planner gets the rest
  headland_offset: 0.53        # m, from the area edge (as robot_radius; the 0.58 coverage disc still reaches the edge)
  headland_step: 1.0           # m, pose spacing along the headland
  headland_map_obstacles: true # the headland also runs round the map's obstacles in the area (a fountain; walls the polygon runs over); false: the area's outline only
  headland_obstacle_min_area: 0.25  # m^2, smaller map obstacles (speckles, chair legs) get no ring of their own
  early_plan: true             # a sub-area's first plan is asked for when its headland is planned and computed while the robot drives it (it stood ~4 s for it on simple); taken if the target, the unmapped obstacles and the start still hold
  early_plan_tolerance_cells: 50  # cells, this many new unmapped obstacle cells (a speck of a wall the localizer's error made; none gone: the plan went round those) and the early plan is still taken
  obstacle_clearance: 0.46     # m, a pose the robot drives on is moved at least this far from obstacles (map and the costmap's unmapped ones) before it is sent; poses where it turns in place: turn_clearance; 0: off (move_base spent ~1 min of recoveries on each pose by an unmapped box)
  solid_extent: 3.0            # m, unmapped obstacles no wider than this are filled to their convex hull for the planner and the pose checks (the lidar sees a box's near faces only: its inside looked free and got poses)
  edge_obstacle_band: 0.2      # m, unmapped cells this near the area's edge (or outside) are the virtual walls' scan hits, not obstacles, for the planner and the pose checks (at 0.1 m a corner pose 0.74 m off both edges still read blocked in a CI run: hits 0.1-0.15 m in); this near a map obstacle they are that obstacle seen a few cm off (the localizer's error); arcs and Unstick keep 2 cells
  static_obstacle_dwell: 10.0  # s (sim), an unmapped obstacle cell seen this long in a row is static (a box, a parked machine; not a person walking by) ...
  static_obstacle_memory: 600.0  # s (sim), ... and stays in the targets' and the planner's obstacles this long after it was last seen: move_base's costmap reset forgets it, and a re-plan put 14 poses inside obstacle's box; 0: off
  clear_shift: 0.5             # m, at most this far; a pose needing more (inside an obstacle) is blocked: blocked_wait, one retry, skipped
  u_turn_arcs: true            # a lane change (U-turn) is a half circle of the lane width, driven without stopping (coordinator/arcs.py), where its footprint fits the area
  arc_min_width: 0.4           # m, lane widths driven as arcs: from this ...
  arc_max_width: 1.6           # m, ... to this (wider: stop and turn in place)
  arc_margin: 0.05             # m, the footprint along the arc grown by this stays in the area; its centre circumradius + this off obstacles
  arc_pull_back: 0.6           # m, lane ends move back at most this far for an arc's room (the headland covers the edge they leave)
  arc_entry: 0.15              # m, the arc starts this near the lane's end, the robot still moving
  arc_rate: 1.0                # rad/s, yaw rate on the arc (max_vel_theta)
  give_way: false              # drive off the path of tracked people and machines (GiveWay; parameters: give_way below); off by default until the sustained-motion tracker is proven on missions (obstacle: one brief give-way to the box's corner in one run)
  planner_timeout: 120.0       # s (wall), a /plan_coverage call taking longer fails
  server_timeout: 10.0         # s (wall), wait this long for the navigation action server
give_way:                    # coverage_nav.coordinator.give_way.GiveWayConfig (test_mission_cores checks the two agree)
  give_way_horizon: 4.0        # s, tracks and the robot predicted this far ahead
  give_way_margin: 0.25        # m, added to circumradius + track radius: nearer is a threat
  give_way_clearance: 0.25     # m, the robot drives this far past the threat distance off the track's path line
  give_way_turn_time: 3.0      # s, with the robot on a track's path line, the track is a threat whichever way it walks while, turned round, it would reach the robot within this long
  give_way_speed: 0.9          # m/s, largest speed of the escape drive (running ahead of a 1 m/s person)
  give_way_turn_speed: 1.0     # rad/s, largest turn rate of that drive
  give_way_brake: 0.8          # m/s^2, the drive is never faster than stops it in its room at this deceleration (acc_lim_x 1.0)
  give_way_latency: 0.3        # s, the pose a tick acts on is this old, on top of the tick interval: the brake allows for both
  give_way_edge_limit: 0.0     # m, the footprint never leaves the area by more (the mission's bound: 0.1; 0.05 ended 0.09 outside)
  give_way_obstacle_clearance: 0.45  # m, ... and this far from map and costmap obstacles
  give_way_field_period: 1.0   # s (sim), the costmap's obstacles are re-read this often while giving way
  give_way_max_preempts: 3     # times one pose may be pre-empted; then it is skipped once the track has passed
  give_way_timeout: 30.0       # s (sim), a track waited for longer is ignored as long again
moving_obstacles:            # the tracker's feed (coverage_nav.ros.moving_obstacles) and coordinator.tracks.TrackerConfig
  topic: /points_2d            # flat obstacle points in base_link (cloud_filter)
  stale_after: 0.5             # s (sim), older clouds: no tracks
  max_range: 15.0              # m, farther points are left out
  cell: 0.15                   # m, clustering grid; points in 8-connected cells join
  min_points: 3                # points, smaller clusters are noise
  max_extent: 3.0              # m, larger clusters (unmapped walls) are not tracked (a 1.1 m machine is 2.2 m across)
  map_clearance: 0.15          # m, points this near an occupied map cell are the map's
  gate: 0.6                    # m, a cluster farther than this from a track's prediction is not its
  gate_speed: 2.0              # m/s, ... plus this times the time since the track was last seen
  merge_margin: 0.2            # m, a track predicted this near a cluster's extent is in it
  max_age: 0.6                 # s, tracks not seen for longer are dropped
  min_hits: 4                  # updates before a track is reported
  min_speed: 0.25              # m/s, a velocity this fast gives the track's direction
  moving_memory: 3.0           # s, a track is moving this long after its motion last held (a person turning round)
  accel_noise: 3.0             # m/s^2, process noise of the constant-velocity model
  meas_noise: 0.05             # m, std of a cluster centroid
  init_speed_std: 1.5          # m/s, a new track's velocity uncertainty
  path_window: 4.0             # s, a track's direction is the axis of where it walked this long ...
  path_min_length: 1.0         # m, ... once that spreads this far along it (holds through a person's turn)
  motion_window: 1.0           # s, a track is moving when its centroid moved over at least this long (a 0.5 m/s walker: 0.5 m) ...
  motion_max_window: 3.0       # s, ... or any span up to this (a slow machine, a large body)
  motion_distance: 0.4         # m, ... by this much (a box's centroid moved <= 0.34 m in 1 s as faces came into view) ...
  motion_size_factor: 1.0      # 1, ... and this x its cluster's radius (a static body's centroid wanders within it: 0.9 x passing 0.5 m off a box)
  motion_max_residual: 0.12    # 1, ... at about one velocity: the centroids' RMS about that straight walk at most this x its length (a jump as a face comes into view: >= 1/6) ...
  motion_spread_ratio: 2.0     # 1, ... its clusters' radii (at least min_radius) within this ratio (one body: not a box's fragment, then the whole box) ...
  motion_min_spread: 0.08      # m, ... and none smaller than this (one lidar column on a box's face far off slid along it at the robot's speed) ...
  motion_consistency: 0.5      # 1, ... each third of the span (mean position) making this share of its step on (not a creep, a jump, then a stand)
  motion_max_gap: 0.5          # s, ... seen at least this often along it (a coasting track seen again elsewhere is no walk) ...
  motion_max_missed: 1         # updates, ... and missing at most this many in a row (a box's sparse far returns: fragments to hop between)
  static_dwell: 2.5            # s, a cell seen occupied this long (leaky sum) is static: a box, not a walker
  static_memory: 20.0          # s, time constant of that sum's leak
  static_fraction: 0.3         # 1, a cluster with this share of its points on static cells is static
  static_window: 100.0         # m, side of the per-cell evidence grid (at least the map's side + 10)
  min_radius: 0.15             # m, a track's radius is at least this
  max_radius: 1.5              # m, ... and at most this (a 1.1 m machine seen by its near half: ~1.3)
