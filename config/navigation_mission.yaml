# Coverage missions only: loaded over config/navigation/*.yaml into move_base's namespace by
# launch/coverage.launch (the navigation defaults stay as they are).
recovery_behaviors:          # backing up first: lane ends stop near the virtual walls, where a
                             # turn in place would sweep the footprint's corners into them
  - {name: backup_recovery, type: "coverage_nav/BackUpRecovery"}
  - {name: conservative_reset, type: "clear_costmap_recovery/ClearCostmapRecovery"}
  - {name: rotate_recovery, type: "rotate_recovery/RotateRecovery"}
  - {name: aggressive_reset, type: "clear_costmap_recovery/ClearCostmapRecovery"}
backup_recovery:             # straight back off a wall
  backup_distance: 0.3       # m, enough to turn at a lane end
  backup_speed: 0.2          # m/s, slow: little room is left behind a stuck robot
DWAPlannerROS:               # the local planner's mission overrides
  xy_goal_tolerance: 0.1     # m, corner stops nearer the pose (less overshoot towards the wall)
global_costmap:              # NavFn follows cost valleys: inflate only up to the lanes
  inflation_layer:           # the local costmap, where DWA checks the footprint, keeps its own
    inflation_radius: 0.50   # m, cost 0 from here: lanes (0.53 off the edge) are driven on the line
    cost_scaling_factor: 10.0  # 1/m, steep: cost falls off within a few cells of a wall
