# coverage_planner node (/plan_coverage). Requests may override the radii (0 = these).
algorithm: boustrophedon     # default when a request leaves `algorithm` empty (DESIGN §5 names)
params: {}                   # per-algorithm parameters, passed as CoverageProblem.params
