# The middle of the `dynamic` scenario (maps/dynamic.world.yaml): a 5 m x 5 m area the
# same person crosses along y = 5, back and forth; one sub-area, small enough for a CI
# mission (test_mission_ros.py). With the path 1 m inside an edge instead, the strip
# between was a trap: 0.58 m off the path at most, inside the area (1 and 3 collisions).
map: ../../maps/dynamic.yaml
actors:
- type: person
  radius: 0.3
  height: 1.8
  speed: 1.0
  loop: false
  start_time: 2.0
  waypoints:
  - [-1.5, 5.0]
  - [11.5, 5.0]
robot:
  start: [3.2, 3.2, 0.0]
area:
- [2.5, 2.5]
- [7.5, 2.5]
- [7.5, 7.5]
- [2.5, 7.5]
