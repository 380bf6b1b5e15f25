# Terrain world 'crest': the crest of a tailings dam, 8 m wide (y = 12 .. 20 m), falling 1.5 deg
# across for drainage; past each crest edge the side slopes (1V:2H, 26.6 deg) fall 5 m to the
# toes. Survey posts (0.3 m squares in the map) stand on both edges.
# Map crest.pgm: the posts drawn as rectangles at 0.1 m (not by make_scenario_maps).
map: crest.yaml
terrain:
  shapes:
  - {type: plane, x: 0.0, y: 16.0, yaw: 1.5708, slope_deg: 1.5}
  - {type: crest, x: 0.0, y: 20.0, yaw: 1.5708, drop: 5.0, face_deg: 26.57}
  - {type: crest, x: 0.0, y: 12.0, yaw: -1.5708, drop: 5.0, face_deg: 26.57}
robot:
  start: [2.0, 16.0, 0.0]
area:
- [1.0, 13.2]
- [39.0, 13.2]
- [39.0, 18.8]
- [1.0, 18.8]
