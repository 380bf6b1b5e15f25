# The middle of the `obstacle` scenario (maps/obstacle.world.yaml): a 6 m x 6 m area around
# the unmapped 1.5 m box, small enough for a CI mission (test_mission_ros.py).
map: ../../maps/obstacle.yaml
obstacles:
- {type: box, x: 5.0, y: 5.0, yaw: 0.3, size: [1.5, 1.5, 1.5]}
robot:
  start: [2.7, 2.7, 0.0]
area:
- [2.0, 2.0]
- [8.0, 2.0]
- [8.0, 8.0]
- [2.0, 8.0]
