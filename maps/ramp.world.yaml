# Terrain world 'ramp': a haul road climbing from a lower bench to an upper one. The road runs
# along x between a cut face (the map's wall at y = 15, with two rock blocks against it) and
# the outer edge, where a berm lines the road and the ground drops 4 m to the bench below.
# The ramp rises 2 m over x = 14 .. 26 m (9.5 deg); a lower windrow lines the face's toe.
# Map ramp.pgm: the face and the blocks drawn as rectangles at 0.1 m (not by make_scenario_maps).
map: ramp.yaml
terrain:
  shapes:
  - {type: ramp, x: 14.0, y: 0.0, yaw: 0.0, length: 12.0, rise: 2.0}
  - {type: berm, points: [[0.0, 2.0], [40.0, 2.0]], height: 0.6, width: 1.6}
  - {type: berm, points: [[0.0, 14.0], [40.0, 14.0]], height: 0.4, width: 1.2}
  - {type: crest, x: 0.0, y: 0.8, yaw: -1.5708, drop: 4.0, face_deg: 60.0}
robot:
  start: [2.0, 8.0, 0.0]
area:
- [1.0, 3.5]
- [39.0, 3.5]
- [39.0, 12.6]
- [1.0, 12.6]
