# What the robot's move_base.launch sets as <param>s, as a file.
base_global_planner: navfn/NavfnROS
base_local_planner: dwa_local_planner/DWAPlannerROS
