// Safety limiter (ROS-free core): a twist_mux-like priority mux of velocity commands, and
// protective fields (ISO 3691-4 style, as industrial safety scanners use them) that stop or
// slow every command against the raw laser scan. The node (src/safety_limiter/
// safety_limiter_node.cpp) only converts messages and calls these classes.
//
// Field model. A twist u = (v, w) drives the footprint along one arc (a straight line when
// w = 0, a turn on the spot when v = 0). Progress along it is measured by the "sweep
// length" m = (|v| + r_c |w|) t: the most any footprint point can have moved (r_c: the
// footprint's circumscribed radius about base_link), so m is the distance driven for a
// straight drive and the corners' arc length for a turn on the spot. The robot, braking
// from u with the curvature kept, covers
//     D_stop(u) = sigma (latency + t_b / 2) + stop_margin,   sigma = |v| + r_c |w|,
//     t_b = max(|v| / brake_decel, |w| / brake_decel_theta)
// i.e. v^2 / (2 a) + latency v + stop_margin for a straight drive. The stop field of u is
// the union of the footprint poses along u's arc from m = 0 to D_stop(u) (the exact swept
// area, not a sampled one: for each return the sweep length at first contact is solved in
// closed form, ray / circle against each footprint edge); the slow field goes on to
// D_slow(u) = D_stop(u) + slow_margin. Reverse motion sweeps the rear, turns sweep the
// corners. A footprint that is not convex is swept as it is.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace coverage_nav {
namespace safety {

using Vec2 = Eigen::Vector2d;
using Polygon = std::vector<Vec2>;

constexpr double kInf = std::numeric_limits<double>::infinity();

/// A planar velocity command or measurement: v forward (m/s), w yaw rate (rad/s, + left).
struct Twist2 {
  double v = 0.0, w = 0.0;
  bool finite() const;
};

/// Field and braking parameters. The robot's own (footprint, limits) come from
/// config/robot.yaml; the rest from config/safety_limiter.yaml.
struct FieldParams {
  Polygon footprint;               // m, base_link, >= 3 vertices
  double footprint_padding = 0.0;  // m, added to the footprint away from the axes (costmap_2d)
  double acc_lim_x = 1.0;          // m/s^2 (robot.yaml)
  double acc_lim_theta = 2.0;      // rad/s^2 (robot.yaml)
  double max_vel_x = 1.0;          // m/s (robot.yaml)
  double max_vel_theta = 1.0;      // rad/s (robot.yaml)
  double brake_decel = 0.0;        // m/s^2 assumed when braking; 0: acc_lim_x
  double brake_decel_theta = 0.0;  // rad/s^2 assumed when braking; 0: acc_lim_theta
  double latency = 0.2;            // s, from a return appearing to the base braking
  double stop_margin = 0.1;        // m, stop field beyond the braking distance
  double slow_margin = 1.0;        // m, slow field beyond the stop field
  double slow_min_scale = 0.3;     // 1, speed scale at the inner edge of the slow field
  double trans_stopped_vel = 0.01; // m/s, |v| below this is no translation
  double rot_stopped_vel = 0.01;   // rad/s, |w| below this is no rotation
};

/// Checks the parameters; `why` names the first one that is wrong.
bool validate(const FieldParams& p, std::string& why);

/// Even-odd point-in-polygon test (points on an edge may go either way).
bool pointInPolygon(const Polygon& poly, const Vec2& p);
/// Distance from p to the polygon's boundary, 0 when p is inside.
double distanceToPolygon(const Polygon& poly, const Vec2& p);

/// Footprint geometry, braking model and the sweep of the protective fields.
class ProtectiveFields {
 public:
  /// @param p  parameters that passed validate()
  explicit ProtectiveFields(const FieldParams& p);

  const FieldParams& params() const { return p_; }
  /// The padded footprint the fields are made of.
  const Polygon& footprint() const { return fp_; }
  /// Circumscribed radius of the padded footprint about base_link (m).
  double circumscribedRadius() const { return rc_; }
  /// Linear / angular deceleration of the braking model.
  double brakeDecel() const;
  double brakeDecelTheta() const;

  /// False when u is below the stopped thresholds: it sweeps nothing (no field).
  bool moving(const Twist2& u) const;
  /// Time to brake from u to rest with the curvature kept (s).
  double brakingTime(const Twist2& u) const;
  /// Sweep length while the robot reacts and brakes, without the margin:
  /// sigma (latency + t_b / 2); for a straight drive v^2 / 2a + latency |v| (m).
  double brakingDistance(const Twist2& u) const;
  /// D_stop(u), D_slow(u): lengths of the fields (sweep length, m); 0 when not moving.
  double stopDistance(const Twist2& u) const;
  double slowDistance(const Twist2& u) const;

  /// Sweep length along u's arc at which the footprint first touches p (base_link): 0 when
  /// p is inside the footprint, +inf when u is not moving or the sweep never reaches p.
  double contactDistance(const Twist2& u, const Vec2& p) const;
  /// p lies in u's stop / slow field.
  bool inStopField(const Twist2& u, const Vec2& p) const;
  bool inSlowField(const Twist2& u, const Vec2& p) const;
  /// Speed scale for a return first touched at sweep length `contact` in u's slow field:
  /// 1 outside, falling linearly to slow_min_scale at the stop field's edge (and inside it).
  double slowScale(const Twist2& u, double contact) const;

  /// u scaled down (curvature kept) to within max_vel_x and max_vel_theta.
  Twist2 clampToLimits(const Twist2& u) const;

  /// The field's name for u: front, rear, front_left, front_right, rear_left, rear_right,
  /// rotate_left, rotate_right, or none when u is not moving.
  std::string fieldName(const Twist2& u) const;

 private:
  FieldParams p_;
  Polygon fp_;
  double rc_ = 0.0;
};

/// One input of the mux (twist_mux's `topics` entries).
struct MuxInput {
  std::string name;
  std::string topic;
  double timeout = 0.5;  // s, the input is live while its last message is younger
  int priority = 0;      // the highest live priority wins
};

/// twist_mux-like selection: the highest-priority input whose last accepted message is
/// younger than its timeout wins (on a tie, the most recent message). Non-finite commands
/// are rejected: dropped as if they never came (the input is not refreshed) and counted.
class TwistMux {
 public:
  /// Checks the inputs (names and topics non-empty and unique, timeouts > 0).
  static bool validate(const std::vector<MuxInput>& inputs, std::string& why);
  explicit TwistMux(std::vector<MuxInput> inputs);

  const std::vector<MuxInput>& inputs() const { return inputs_; }
  /// A command of input `index` received at `now` (s). False when rejected (non-finite).
  bool push(std::size_t index, const Twist2& cmd, double now);
  /// The winning input at `now`, or -1 when none is live.
  int select(double now) const;
  /// The last accepted command of input `index`.
  const Twist2& command(std::size_t index) const { return slots_[index].cmd; }
  std::uint64_t rejected() const { return rejected_; }

 private:
  struct Slot {
    Twist2 cmd;
    double stamp = -kInf;
  };
  std::vector<MuxInput> inputs_;
  std::vector<Slot> slots_;
  std::uint64_t rejected_ = 0;
};

/// A laser scan's geometry (sensor_msgs/LaserScan names) and its mount in base_link.
struct ScanGeometry {
  double angle_min = 0.0, angle_increment = 0.0;
  double range_min = 0.0, range_max = kInf;
  double mount_x = 0.0, mount_y = 0.0, mount_yaw = 0.0;  // scan frame in base_link
};

/// The valid returns of a scan in base_link: finite, within [range_min, range_max]; NaN,
/// +-inf and out-of-range readings are dropped. `out` is cleared first.
void scanReturns(const ScanGeometry& g, const std::vector<float>& ranges, std::vector<Vec2>& out);

/// Limiter parameters beyond the fields.
struct LimiterParams {
  double scan_timeout = 0.3;  // s, an older scan stops the robot
  double odom_timeout = 0.5;  // s, an older odometry stops the robot
  int min_valid_returns = 1;  // a scan with fewer valid returns is blind
};

enum class State { kClear, kSlow, kStop, kStale, kBlind, kNoInput };
const char* stateName(State s);

/// What one evaluation decided.
struct Decision {
  State state = State::kNoInput;
  Twist2 cmd_in;                // the (clamped) command of the winning input
  Twist2 cmd_out;               // what the base gets
  double scale = 0.0;           // cmd_out = scale * cmd_in (0 when stopped)
  std::string field = "none";   // the field that decided (fieldName), or of the command
  std::string field_source;     // "command", "current" or "" (which twist's field decided)
  std::string reason;           // a readable why
  double stop_distance = 0.0;   // m, D_stop of the deciding twist
  double slow_distance = 0.0;   // m, D_slow of the deciding twist
  double free_distance = kInf;  // m, sweep length to the first contact along the deciding twist
  double nearest_range = kInf;  // m, the return nearest the footprint: range from base_link
  double nearest_bearing = 0.0; // rad, its bearing in base_link
  double nearest_clearance = kInf;  // m, its distance to the footprint (0: inside)
  double scan_age = kInf, odom_age = kInf;  // s
};

/// Interventions so far: a moving command limited for a reason counts once when that
/// reason begins (rising edge), and its duration adds to the times.
struct Counters {
  std::uint64_t stops = 0, slowdowns = 0, stale_stops = 0, blind_stops = 0;
  double stop_time = 0.0;  // s, a moving command held at zero (stop, stale, blind)
  double slow_time = 0.0;  // s, a moving command slowed
};

/// The decision: the latest scan and odometry, the mux's winner -> the command for the base.
class SafetyLimiter {
 public:
  SafetyLimiter(const FieldParams& fields, const LimiterParams& params);

  const ProtectiveFields& fields() const { return fields_; }
  const LimiterParams& params() const { return p_; }

  /// A scan's valid returns (base_link) taken at `stamp` (s). `valid` false: the scan could
  /// not be used at all (no TF, bad geometry): blind, with `why` as the reason.
  void setScan(const std::vector<Vec2>& returns, double stamp, bool valid = true, const std::string& why = "");
  /// The base's velocity (odometry twist in base_link) measured at `stamp` (s).
  void setOdom(const Twist2& current, double stamp);

  /// Decides at `now` (s) for the winning input's command (`cmd` null: no live input).
  Decision evaluate(double now, const Twist2* cmd);
  const Counters& counters() const { return counters_; }

 private:
  void account(const Decision& d, double now);

  ProtectiveFields fields_;
  LimiterParams p_;
  std::vector<Vec2> returns_;
  double scan_stamp_ = -kInf;
  bool scan_valid_ = false;
  bool have_scan_ = false;
  std::string scan_why_;
  Twist2 current_;
  double odom_stamp_ = -kInf;
  bool have_odom_ = false;
  Counters counters_;
  State last_intervention_ = State::kClear;  // kClear: none
  double last_eval_ = -kInf;
};

}  // namespace safety
}  // namespace coverage_nav
