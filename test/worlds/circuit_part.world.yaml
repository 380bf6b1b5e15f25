# The south-west corner of the `circuit` scenario (maps/circuit.world.yaml): 6.5 m x 6.5 m
# between the map's outer wall and the fountain, whose rounded south-west side cuts into the
# area's north-east corner; small enough for a CI mission (test_mission_ros.py).
map: ../../maps/circuit.yaml
robot:
  start: [4.0, 2.5, 0.0]
area:
- [3.0, 1.5]
- [9.5, 1.5]
- [9.5, 8.0]
- [3.0, 8.0]
