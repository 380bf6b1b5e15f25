# Loaded into move_base (global_planner's cost names at move_base's level, as found in the wild).
shutdown_costmaps: false

controller_frequency: 10.0
controller_patience: 3.0

planner_frequency: 1.0
planner_patience: 5.0

oscillation_timeout: 10.0
oscillation_distance: 0.2

conservative_reset_dist: 0.2

cost_factor: 1.0
neutral_cost: 55
lethal_cost: 253
