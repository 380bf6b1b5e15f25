# Global planner (navfn / global_planner names).
NavfnROS:                    # the global planner's namespace, as in ROS
  allow_unknown: true        # plan through unknown cells (at the highest cost)
  default_tolerance: 0.0     # m, a blocked goal is refused (not moved)
  use_dijkstra: true         # false: A* on 8-connected edge costs
  neutral_cost: 50.0         # cost of crossing a free cell
  cost_factor: 3.0           # times the cell cost on top of neutral_cost
  escape_distance: 0.5       # m, inscribed cells around the start may be crossed to get out
