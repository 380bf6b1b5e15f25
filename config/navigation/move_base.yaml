# move_base state machine (move_base names; move_base's defaults where a line is missing).
base_global_planner: navfn/NavfnROS  # the only global planner here (NavFn-like, src/navigation)
base_local_planner: dwa_local_planner/DWAPlannerROS  # the only local planner (move_base's default
                             # base_local_planner/TrajectoryPlannerROS is not implemented: refused)
planner_frequency: 1.0       # Hz, re-plan while driving: new obstacles reroute (0: only on failure)
controller_frequency: 10.0   # Hz, control cycle; cancel and new goals act within one
planner_patience: 5.0        # s without a plan before recovery
controller_patience: 3.0     # s without a valid command before recovery
oscillation_timeout: 10.0    # s without moving oscillation_distance before recovery
oscillation_distance: 0.5    # m, moving less than this counts as oscillating
max_planning_retries: -1     # unlimited: planner_patience bounds the retries instead
recovery_behavior_enabled: true  # recoveries run (the list below) before a goal is aborted
recovery_behaviors:          # in order, each once, before the goal is aborted
  - {name: conservative_reset, type: "clear_costmap_recovery/ClearCostmapRecovery"}
  - {name: aggressive_reset, type: "clear_costmap_recovery/ClearCostmapRecovery"}
  - {name: rotate_recovery, type: "rotate_recovery/RotateRecovery"}
  - {name: backup_recovery, type: "coverage_nav/BackUpRecovery"}
conservative_reset:          # forget far obstacles (moved people, stale marks)
  reset_distance: 3.0        # m, obstacles farther than this are forgotten
aggressive_reset:            # forget all but the nearest
  reset_distance: 2.32       # m, 4 x the footprint's circumradius (move_base's default rule)
backup_recovery:             # ours: straight back, where turning would touch
  backup_distance: 0.5       # m, enough to turn in place afterwards
  backup_speed: 0.2          # m/s, slow: little room is left behind a stuck robot
