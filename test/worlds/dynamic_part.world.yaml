# Part of the `dynamic` scenario (maps/dynamic.world.yaml): a 5 m x 4 m area whose lower
# strip the same person crosses along y = 5, back and forth (the headland and the lanes
# below y = 6.2 are near the person's path); one sub-area, small enough for a CI mission
# (test_mission_ros.py). Centred on the path, the robot gave way most of the time (13-24+ sim min).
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
  start: [3.2, 7.3, 0.0]
area:
- [2.5, 4.0]
- [7.5, 4.0]
- [7.5, 8.0]
- [2.5, 8.0]
