# /safety/state: what the safety_limiter decided in its latest cycle (docs/architecture.md §5, issue 20).
# Distances of the fields are "sweep lengths": metres driven for a straight drive, metres
# of the corners' arc for a turn on the spot (include/coverage_nav/safety_limiter.h).
Header header                 # stamp: the cycle's time; frame_id: the robot frame (bearings)
string state                  # clear | slow | stop | stale | blind | no_input
string reason                 # why, in words
string active_input           # name of the mux input that won ("" when none is live)
string active_field           # field that decided (or the command's when clear): none, front, rear,
                              # front_left, front_right, rear_left, rear_right, rotate_left, rotate_right
string field_source           # command | current ("" when no field was evaluated)
float32 scale                 # 1, cmd_out = scale * cmd_in (0 when stopped)
float32 stop_distance         # m, length of the deciding stop field (braking distance + stop_margin)
float32 slow_distance         # m, length of the deciding slow field (stop field + slow_margin)
float32 free_distance         # m, sweep to the first return along the deciding field (+inf: none in reach)
float32 nearest_range         # m, the return nearest the footprint: its range from the robot frame (+inf: none)
float32 nearest_bearing       # rad, its bearing (0 ahead, + left)
float32 nearest_clearance     # m, its distance to the footprint (0: inside)
float32 scan_age              # s, age of the scan used
float32 odom_age              # s, age of the odometry used
geometry_msgs/Twist cmd_in    # the winning input's command (clamped to max_vel_x / max_vel_theta)
geometry_msgs/Twist cmd_out   # what /cmd_vel got
# Interventions so far: a moving command limited for one reason counts once as that reason
# begins; the times add up while it lasts.
uint32 stops                  # protective stops (a return in a stop field)
uint32 slowdowns              # slow-downs (a return in a slow field)
uint32 stale_stops            # stops for a scan older than scan_timeout or odometry older than odom_timeout
uint32 blind_stops            # stops for a scan with no valid return (or one that could not be used)
uint32 rejected_commands      # input messages dropped as non-finite
float64 stop_time             # s, a moving command held at zero (stop, stale, blind)
float64 slow_time             # s, a moving command slowed
