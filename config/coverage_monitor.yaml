# coverage_monitor node: what the robot believes it has covered (docs/architecture.md §5, §7);
# the disc swept is /robot/coverage_radius (config/robot.yaml), as the sim's recorder uses.
map_frame: map             # frame of /map and /coverage_area
base_frame: base_link      # the robot's localized pose: TF map_frame -> base_frame
rate: 10.0                 # Hz (sim time), TF samples swept into the grid: 0.1 m apart at 1 m/s
publish_rate: 2.0          # Hz (sim time), /coverage/grid and /coverage/percent: enough for viewers
jump_distance: 1.0         # m, a pose this far from the last starts a new stroke (relocalization)
