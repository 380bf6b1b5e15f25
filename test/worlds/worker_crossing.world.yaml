# A worker crossing the robot's lanes again and again (issue 20): an 18 m x 10 m area of
# the open yard (people_yard, scripts/make_scenario_maps --test-maps), two sub-areas; the
# worker walks a bow-tie loop at 0.9 m/s, each diagonal right across the area (so across
# the lanes whichever way they run), the legs back 1.5 m outside it: in the area about half
# of every 83 s lap. Avoiding nothing, as the simulator's actors do.
map: people_yard.yaml
actors:
- type: person
  radius: 0.3
  height: 1.8
  speed: 0.9
  loop: true
  start_time: 5.0
  waypoints:
  - [-1.5, -1.5]
  - [19.5, 11.5]
  - [19.5, -1.5]
  - [-1.5, 11.5]
robot:
  start: [1.0, 1.0, 0.0]
area:
- [0.0, 0.0]
- [18.0, 0.0]
- [18.0, 10.0]
- [0.0, 10.0]
