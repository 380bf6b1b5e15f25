# Terrain world 'dump_edge': a waste-dump platform (x = 0 .. 30 m) graded 1 deg up towards its
# crest at x = 30 m (water drains away from the edge), where it ends in an 8 m drop down the
# tipped material's angle of repose (37 deg). Older dumps (the map's walls) close the back and
# the sides; a dozer (a box the map lacks) is parked on the platform.
# Map dump_edge.pgm: the walls drawn as rectangles at 0.1 m (not by make_scenario_maps).
map: dump_edge.yaml
terrain:
  shapes:
  - {type: plane, x: 30.0, y: 0.0, yaw: 0.0, slope_deg: 1.0}
  - {type: crest, x: 30.0, y: 0.0, yaw: 0.0, drop: 8.0, face_deg: 37.0}
obstacles:
- {type: box, x: 12.0, y: 24.0, yaw: 0.4, size: [4.0, 2.5, 2.5]}
robot:
  start: [3.0, 12.0, 0.0]
area:
- [2.0, 2.0]
- [27.5, 2.0]
- [27.5, 20.5]
- [2.0, 20.5]
