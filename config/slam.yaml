# Graph SLAM (src/slam; docs/architecture.md §5): gmapping's names where the concept is theirs,
# slam_toolbox's for loop closure and the search windows, amcl's for the initial pose.
# Loaded by launch/slam.launch into the node's private namespace. The defaults in the code
# (include/coverage_nav/slam/*.hpp, ros/node_params.hpp) are the same values. Tuned for
# cloud_filter's /scan (360 one-degree bins at 10 Hz, the lidar's range band of
# config/robot.yaml, the body already cropped) on a base driving at up to 1 m/s.

# Frames (REP-105: map -> odom -> base_link); the scan's frame comes from its header
base_frame: base_link           # the robot frame whose pose is mapped (REP-105)
odom_frame: odom                # odometry frame: map->odom is the correction published
map_frame: map                  # the frame of /map and /slam_pose

# Where the map frame is: the robot's start pose in it (in simulation the world's start,
# so that the SLAM map lines up with the world's map)
initial_pose_x: 0.0             # m, map pose of odometry's origin (the world start in sim)
initial_pose_y: 0.0             # m, the same, y
initial_pose_a: 0.0             # rad, the same, yaw

# Timing
map_update_interval: 5.0        # s of scan time between map rebuilds (in their own thread)
transform_publish_period: 0.05  # s between map->odom broadcasts, stamped this far ahead; 0: none
transform_timeout: 0.2  # s to wait for a scan's odom->base_link before dropping it (two scans)

# Ranges
maxRange: 0.0  # m, at or beyond: no return; 0: the scan's own range_max (the lidar's)
maxUrange: 20.0  # m, hits beyond are neither matched nor mapped; no-return beams clear to here

# Keyframes (gmapping's update rule)
linearUpdate: 0.25              # m of odometry travel per keyframe: every 2-3 scans at full speed
angularUpdate: 0.2  # rad of turn per keyframe: the prior stays well inside the yaw window
temporalUpdate: -1.0            # s; < 0: no keyframes while standing still (they would add nothing)

# Sequential scan matching (scan to the submap of recent keyframes)
minimumScore: 0.25  # response (0..1) below which the match is not trusted and odometry is used
correlation_search_space_dimension: 0.8  # m, full width of the x/y window: +-0.4 m per keyframe
correlation_search_space_resolution: 0.05  # m, cell of the matching grid and x/y step of the search
correlation_search_space_smear_deviation: 0.1 # m, Gaussian smear of the matching grid: its basin
coarse_search_angle_offset: 0.2  # rad, half-width of the yaw window (odometry errs < 1 deg)
coarse_angle_resolution: 0.0349               # rad, largest yaw step (near scans need no finer)
fine_search_angle_offset: 0.00349  # rad, smallest yaw step (far points: one cell per step)
scan_buffer_size: 15                          # keyframes in the submap: about 4 m of travel
scan_buffer_maximum_scan_distance: 10.0       # m, farther keyframes leave the submap

# Loop closure
do_loop_closing: true           # match revisits to old keyframes: no doubled walls
loop_search_maximum_distance: 4.0  # m, older keyframes this near the estimate are candidates
loop_match_minimum_chain_size: 5  # consecutive candidates (1.25 m of an old pass) to match against
loop_match_minimum_response_fine: 0.55  # response (0..1) a closure needs (sequential: ~0.9)
loop_search_space_dimension: 4.0  # m, full width of the x/y window: +-2 m of accumulated drift
loop_search_space_resolution: 0.05            # m, cell of the loop matching grid
loop_search_space_smear_deviation: 0.1        # m, its smear
loop_search_minimum_travel_distance: 6.0  # m of travel before an old keyframe counts as a revisit
loop_search_spacing: 1.0  # m of travel after a closure before the next search (0: every keyframe)
loop_huber_delta: 1.0  # sigma: loop residuals beyond weigh linearly (robust kernel)
loop_outlier_chi2: 25.0  # a loop edge left beyond this chi^2 by the solve is switched off

# Occupancy grid (gmapping's trinary output: -1 unknown, 0 free, 100 occupied)
delta: 0.05                     # m per cell, as the maps in maps/
xmin: -10.0  # m, the grid covers at least [xmin, xmax] x [ymin, ymax] and grows to the data
ymin: -10.0                     # m, see xmin
xmax: 10.0                      # m, see xmin
ymax: 10.0                      # m, see xmin
occ_thresh: 0.25  # occupied when more than this share of the beams reaching a cell end in it
