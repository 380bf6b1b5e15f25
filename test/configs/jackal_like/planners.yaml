# Loaded into move_base: the launch file's <param>s, with DWA as the local planner
# (TrajectoryPlannerROS, the launch file's choice, is not implemented here).
base_global_planner: navfn/NavfnROS
base_local_planner: dwa_local_planner/DWAPlannerROS
