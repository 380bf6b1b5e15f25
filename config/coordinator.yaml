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
  pass_distance: 0.35          # m, a pose on a straight run counts as reached this near
  corner_angle: 0.5            # rad, poses where the path turns more are driven to exactly
  skip_new_fraction: 0.03      # 1, a pose adding less than this of its disc is skipped
  min_gap_cells: 12            # cells, smaller uncovered crumbs are not re-planned
  exclude_after_failures: 2    # failed poses over a cell before it leaves later targets
  robot_radius: 0.42           # m, planner's configuration-space radius (config/coverage_planner.yaml)
  coverage_radius: 0.58        # m, r_c (config/robot.yaml)
  planner_timeout: 120.0       # s (wall), a /plan_coverage call taking longer fails
  server_timeout: 10.0         # s (wall), wait this long for the navigation action server
