# Coverage missions only: loaded over config/navigation/*.yaml into the move_base node's
# namespace by launch/coverage.launch (the navigation defaults stay as they are).
# Lane ends sit turn_clearance (config/coordinator.yaml) off the virtual walls, and the
# robot often stops a little past them: backing up is then the only way out (turning in
# place would sweep the footprint's corners into the wall), so it is the first recovery,
# not the fourth (it was reached after ~20 s of clearing and rotating).
recovery_behaviors:
  - {name: backup_recovery, type: "coverage_nav/BackUpRecovery"}
  - {name: conservative_reset, type: "clear_costmap_recovery/ClearCostmapRecovery"}
  - {name: rotate_recovery, type: "rotate_recovery/RotateRecovery"}
  - {name: aggressive_reset, type: "clear_costmap_recovery/ClearCostmapRecovery"}
backup_recovery:
  backup_distance: 0.3       # m, enough to turn at a lane end
  backup_speed: 0.2          # m/s
DWAPlannerROS:
  xy_goal_tolerance: 0.1     # m, corner stops nearer the pose (less overshoot towards the wall)
# NavFn's paths follow the global costmap's cost valleys: with the walls' inflation reaching
# 1 m, a run planned 0.5 m off a virtual wall was driven 0.7 m off it (its edge strip left
# uncovered). The mission's global costmap inflates only to just short of the lanes' distance
# from the edge (robot_radius in config/coordinator.yaml); the local costmap, which DWA
# checks the footprint on, keeps its own inflation.
global_costmap:
  inflation_layer:
    inflation_radius: 0.50   # m, cost 0 from 0.50 m off an obstacle cell (lanes run 0.53 off the edge). Not
                             # 0.45: paths may pass an unmapped box 0.45 off it; with amcl (whole obstacle)
                             # the robot stopped for good with its centre 0.46 m off the box's corner
    cost_scaling_factor: 10.0
