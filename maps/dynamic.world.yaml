# Scenario 'dynamic', written by scripts/make_scenario_maps (do not edit by hand).
map: dynamic.yaml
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
  start: [1.0, 1.0, 0.0]
area:
- [0.0, 0.0]
- [10.0, 0.0]
- [10.0, 10.0]
- [0.0, 10.0]
