# coverage_monitor node: what the robot believes it has covered (DESIGN §5, §7).
map_frame: map             # frame of /map and /coverage_area
base_frame: base_link      # the robot's localized pose: TF map_frame -> base_frame
rate: 10.0                 # Hz (sim time), TF samples swept into the grid
publish_rate: 2.0          # Hz (sim time), /coverage/grid and /coverage/percent
jump_distance: 1.0         # m, a pose this far from the last starts a new stroke (relocalization)
