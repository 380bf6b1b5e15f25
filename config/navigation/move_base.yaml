# move_base state machine (move_base names).
planner_frequency: 1.0       # Hz, re-plan while driving (0: only on failure)
controller_frequency: 10.0   # Hz, control cycle; cancel and new goals act within one
planner_patience: 5.0        # s without a plan before recovery
controller_patience: 3.0     # s without a valid command before recovery
oscillation_timeout: 10.0    # s without moving oscillation_distance before recovery
oscillation_distance: 0.5    # m
max_planning_retries: -1
recovery_behavior_enabled: true
odom_topic: /odom
recovery_behaviors:
  - {name: conservative_reset, type: "clear_costmap_recovery/ClearCostmapRecovery"}
  - {name: aggressive_reset, type: "clear_costmap_recovery/ClearCostmapRecovery"}
  - {name: rotate_recovery, type: "rotate_recovery/RotateRecovery"}
  - {name: backup_recovery, type: "coverage_nav/BackUpRecovery"}
conservative_reset:
  reset_distance: 3.0        # m, obstacles farther than this are forgotten
aggressive_reset:
  reset_distance: 2.32       # m, 4 x circumscribed radius
backup_recovery:
  backup_distance: 0.5       # m
  backup_speed: 0.2          # m/s
