# Scenario 'simple', written by scripts/make_scenario_maps (do not edit by hand).
map: simple.yaml
robot:
  start: [1.0, 1.0, 0.0]
area:
- [0.0, 0.0]
- [10.0, 0.0]
- [10.0, 10.0]
- [0.0, 10.0]
