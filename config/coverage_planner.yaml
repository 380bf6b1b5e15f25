# coverage_planner node (/plan_coverage). Requests may override the radii (0 = these).
algorithm: boustrophedon     # default when a request leaves `algorithm` empty (DESIGN §5 names)
robot_radius: 0.42           # m, keeps poses collision-free: inscribed radius of the 0.80 x 0.84 m Panther
coverage_radius: 0.58        # m, r_c: circumscribed radius of the footprint (DESIGN §4)
params: {}                   # per-algorithm parameters, passed as CoverageProblem.params
