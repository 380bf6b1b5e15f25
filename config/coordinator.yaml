# coordinator node (/coverage_mission). `mission:` is coverage_nav.coordinator.mission.
# MissionConfig, which declares each parameter once with its unit (test_mission_cores checks
# that the two agree); the rest are the node's own.
tick_rate: 10.0              # Hz (sim time), behaviour-tree ticks and feedback
obstacle_topic: /move_base/global_costmap/costmap  # lethal cells the map lacks go to the planner; "" = none
report_root: results         # missions write results/coverage_mission-<stamp>/ unless told otherwise
record: true                 # write mission.bag beside the report
robot_config: ""             # "" = config/robot.yaml (footprint and speed limits for the figures)
mission:
  algorithm: boustrophedon     # default planner when a goal leaves `algorithm` empty
  navigation: move_base        # default when a goal leaves `navigation` empty: move_base | rl
  navigation_servers: {move_base: /move_base, rl: /rl_controller}  # MoveBase action per kind
  subarea_size: 5.0            # m, side of the sub-area tiles (a goal's 0 means this)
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
  min_gap_cells: 12            # cells, smaller uncovered crumbs are not re-planned
  exclude_after_failures: 2    # failed poses over a cell before it leaves later targets
  unstick_distance: 0.65       # m, a robot nearer the area edge after a failed pose is driven straight off it before the retry (its footprint touches the virtual wall: move_base finds no command there); 0: off
  unstick_speed: 0.2           # m/s, that drive
  unstick_time: 4.0            # s (sim), at most this long
  robot_radius: 0.50           # m, planner's radius: lanes this far from the area edge (inscribed 0.42 + padding 0.02 + 1.5 cells; move_base refuses nearer poses)
  approach_distance: 1.5      # m, a pose nearer the edge than turn_clearance and farther than this from the robot is approached through a stop turn_clearance off the edge
  jog_tolerance: 0.08          # m, plan poses off the line of their neighbours by less are dropped (a planner's cell-sized jogs would each be a stop and two turns)
  rejoin_distance: 0.8         # m, a lane whose end turn moved off the edge goes back to the planned line this far from the turn (a lane along a wall stays on it)
  approach_angle: 0.4          # rad, a nearer pose at the edge gets the stop too when the way to it heads into the edge more steeply than this
  turn_clearance: 0.66         # m, poses where the robot turns in place move this far from the area edge (circumscribed 0.58 + padding + cells); 0: off
  corner_turn_clearance: 0.74  # m, the same in a corner of the area (two edges): arriving along one wall the robot stops a few cm short of the pose's offset from the other; at 0.66 it could not turn there (stalls up to 100 s); 0: as turn_clearance
  coverage_radius: 0.58        # m, r_c (config/robot.yaml)
  headland: true               # each sub-area first drives its piece of the area's outline, headland_offset inside it; the planner gets the rest
  headland_offset: 0.50        # m, from the area edge (inscribed 0.42 + margin; the 0.58 coverage disc still reaches the edge)
  headland_step: 1.0           # m, pose spacing along the headland
  obstacle_clearance: 0.46     # m, a pose the robot drives on is moved at least this far from obstacles (map and the costmap's unmapped ones) before it is sent; poses where it turns in place: turn_clearance; 0: off (move_base spent ~1 min of recoveries on each pose by an unmapped box)
  solid_extent: 3.0            # m, unmapped obstacles no wider than this are filled to their convex hull for the planner and the pose checks (the lidar sees a box's near faces only: its inside looked free and got poses)
  clear_shift: 0.5             # m, at most this far; a pose needing more (inside an obstacle) is blocked: blocked_wait, one retry, skipped
  give_way: false              # drive off the path of tracked people (GiveWay); off: the unmapped box of `obstacle` was taken for a walker and the escape left the area by 0.56 m; with it on, `dynamic` had 1-3 collisions instead of 26
  planner_timeout: 120.0       # s (wall), a /plan_coverage call taking longer fails
  server_timeout: 10.0         # s (wall), wait this long for the navigation action server
