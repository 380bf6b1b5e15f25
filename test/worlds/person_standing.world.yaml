# A person standing in the robot's path for 60 s, then leaving (issue 20): a 10 m x 6 m
# area of the open yard (people_yard), one sub-area. The robot starts heading east and
# drives the headland along the south edge first, 0.53 m inside it; the person walks onto
# that line 3.5 m ahead of the robot (arriving at 6.4 s), stands there 60 s, then walks
# out of the area and stays outside (`once`).
map: people_yard.yaml
actors:
- type: person
  radius: 0.3
  height: 1.8
  speed: 1.0
  loop: false
  once: true
  start_time: 4.0
  waypoints:
  - [4.5, -1.8]
  - [4.5, 0.55]
  - [6.0, -2.0]
  wait: [0.0, 60.0, 0.0]
robot:
  start: [1.0, 1.0, 0.0]
area:
- [0.0, 0.0]
- [10.0, 0.0]
- [10.0, 6.0]
- [0.0, 6.0]
