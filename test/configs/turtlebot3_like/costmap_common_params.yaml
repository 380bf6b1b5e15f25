# Loaded into move_base/global_costmap and move_base/local_costmap (pre-Hydro: no plugins).
obstacle_range: 2.5
raytrace_range: 3.0

footprint: [[-0.2, -0.15], [-0.2, 0.15], [0.08, 0.15], [0.08, -0.15]]

inflation_radius: 0.8
cost_scaling_factor: 4.0

map_type: costmap
observation_sources: scan
scan: {sensor_frame: base_scan, data_type: LaserScan, topic: scan, marking: true, clearing: true}
