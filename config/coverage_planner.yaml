# coverage_planner node (/plan_coverage, docs/architecture.md §5). The radii a request leaves 0
# default to the robot description's (/robot): robot_radius = the footprint's half width,
# coverage_radius = its coverage_radius.
algorithm: boustrophedon     # when a request leaves it empty: fewest turns on open areas
finish: gaps                 # gaps: our gap-filling finish on top; none: the algorithm's own plan
# per-algorithm parameters (CoverageProblem.params): the planners' own. Missions fill gaps to
# 0.99 of the coverable pixels, not the planners' 0.999: the last 1 % is a 1-px strip at the
# walls that no pose can aim at within the path-tracking error, and 0.999 adds ~30 % of poses
params: {fill_goal: 0.99}    # per algorithm: CoverageProblem.params
