# coverage_planner node (/plan_coverage, docs/architecture.md §5). The radii a request leaves 0
# default to the robot description's (/robot): robot_radius = the footprint's half width,
# coverage_radius = its coverage_radius.
algorithm: boustrophedon     # when a request leaves it empty: fewest turns on open areas
finish: gaps                 # gaps: our gap-filling finish on top; none: the algorithm's own plan
params: {}                   # per-algorithm parameters (CoverageProblem.params): the planners' own
