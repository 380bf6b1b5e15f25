# Scenario 'obstacle', written by scripts/make_scenario_maps (do not edit by hand).
map: obstacle.yaml
obstacles:
- type: box
  x: 5.0
  y: 5.0
  yaw: 0.3
  size: [1.5, 1.5, 1.5]
robot:
  start: [1.0, 1.0, 0.0]
area:
- [0.0, 0.0]
- [10.0, 0.0]
- [10.0, 10.0]
- [0.0, 10.0]
