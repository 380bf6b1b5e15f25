# A second vehicle in the sector (issue 20): a machine actor (a 1.1 m disc, 2.0 m high) at
# 1.5 m/s on a loop that drives along a 14 m x 9 m area of the open yard (people_yard)
# 2.5 m inside its south edge, then round outside the east and north edges, and right
# across it at x = 7 back south; 44 s a lap, in the area about half of it. It avoids
# nothing, as the simulator's actors do.
map: people_yard.yaml
actors:
- type: machine
  radius: 1.1
  height: 2.0
  speed: 1.5
  loop: true
  start_time: 8.0
  waypoints:
  - [-2.4, 2.5]
  - [16.4, 2.5]
  - [16.4, 11.2]
  - [7.0, 11.2]
  - [7.0, -2.4]
robot:
  start: [1.0, 1.0, 0.0]
area:
- [0.0, 0.0]
- [14.0, 0.0]
- [14.0, 9.0]
- [0.0, 9.0]
