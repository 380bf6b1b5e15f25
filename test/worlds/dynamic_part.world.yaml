# The middle of the `dynamic` scenario (maps/dynamic.world.yaml): a 6 m x 6 m area that
# the same person crosses along y = 5, back and forth, small enough for a CI mission
# (test_mission_ros.py).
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
  start: [2.7, 2.7, 0.0]
area:
- [2.0, 2.0]
- [8.0, 2.0]
- [8.0, 8.0]
- [2.0, 8.0]
