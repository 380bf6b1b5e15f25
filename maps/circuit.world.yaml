# Scenario 'circuit', written by scripts/make_scenario_maps (do not edit by hand).
map: circuit.yaml
robot:
  start: [4.0, 2.5, 0.0]
area:
- [3.0, 1.5]
- [17.0, 1.5]
- [17.0, 14.5]
- [3.0, 14.5]
