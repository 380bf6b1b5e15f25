#include "coverage_nav/slam/slam_params.hpp"

#include <cmath>
#include <sstream>

namespace coverage_nav {
namespace slam {

namespace {

class Checker {
 public:
  void positive(const char* name, double v) { require(name, v, v > 0.0, "> 0"); }
  void nonNegative(const char* name, double v) { require(name, v, v >= 0.0, ">= 0"); }
  void unit(const char* name, double v) { require(name, v, v >= 0.0 && v <= 1.0, "in [0, 1]"); }
  void open01(const char* name, double v) { require(name, v, v > 0.0 && v < 1.0, "in (0, 1)"); }
  void finite(const char* name, double v) { require(name, v, true, "finite"); }
  void atLeast(const char* name, double v, double lo) {
    std::ostringstream what;
    what << ">= " << lo;
    require(name, v, v >= lo, what.str());
  }
  void ordered(const char* lo_name, double lo, const char* hi_name, double hi) {
    if (std::isfinite(lo) && std::isfinite(hi) && !(lo < hi)) {
      std::ostringstream s;
      s << lo_name << " (" << lo << ") must be < " << hi_name << " (" << hi << ")";
      errors.push_back(s.str());
    }
  }
  void check(bool ok, const std::string& message) {
    if (!ok) errors.push_back(message);
  }

  std::vector<std::string> errors;

 private:
  void require(const char* name, double v, bool ok, const std::string& what) {
    if (std::isfinite(v) && ok) return;
    std::ostringstream s;
    s << name << " must be " << (what == "finite" ? "a finite number" : "finite and " + what)
      << ", got " << v;
    errors.push_back(s.str());
  }
};

}  // namespace

std::vector<std::string> validateParams(const SlamParams& p) {
  Checker c;
  c.finite("initial_pose_x", p.initial_pose.x);
  c.finite("initial_pose_y", p.initial_pose.y);
  c.finite("initial_pose_a", p.initial_pose.yaw);
  c.nonNegative("maxRange", p.range.max_range);  // 0: the scan's own range_max
  c.positive("maxUrange", p.range.max_usable_range);
  if (p.range.max_range > 0.0)
    c.check(!(p.range.max_usable_range > p.range.max_range),
            "maxUrange must be <= maxRange (usable range within the sensor's range)");
  c.nonNegative("linearUpdate", p.update.linear_update);
  c.nonNegative("angularUpdate", p.update.angular_update);
  c.finite("temporalUpdate", p.update.temporal_update);
  c.unit("minimumScore", p.minimum_score);
  c.positive("correlation_search_space_resolution", p.match_resolution);
  c.positive("correlation_search_space_smear_deviation", p.match_smear);
  c.positive("correlation_search_space_dimension", 2.0 * p.match_window.linear);
  c.nonNegative("coarse_search_angle_offset", p.match_window.angular);
  c.positive("fine_search_angle_offset", p.match_window.angle_step_min);
  c.positive("coarse_angle_resolution", p.match_window.angle_step_max);
  c.ordered("fine_search_angle_offset", p.match_window.angle_step_min - 1e-12,
            "coarse_angle_resolution", p.match_window.angle_step_max);
  c.atLeast("scan_buffer_size", p.scan_buffer_size, 1);
  c.positive("scan_buffer_maximum_scan_distance", p.scan_buffer_maximum_scan_distance);
  c.positive("loop_search_maximum_distance", p.loop.search_maximum_distance);
  c.atLeast("loop_match_minimum_chain_size", p.loop.minimum_chain_size, 1);
  c.unit("loop_match_minimum_response_fine", p.loop.minimum_response);
  c.positive("loop_search_space_dimension", 2.0 * p.loop.window.linear);
  c.positive("loop_search_space_resolution", p.loop.resolution);
  c.positive("loop_search_space_smear_deviation", p.loop.smear);
  c.nonNegative("loop_search_minimum_travel_distance", p.loop.minimum_travel);
  c.nonNegative("loop_search_spacing", p.loop.search_spacing);
  c.positive("loop_huber_delta", p.optimizer.huber_delta);
  c.positive("loop_outlier_chi2", p.optimizer.outlier_chi2);
  c.positive("delta", p.map.resolution);
  c.open01("occ_thresh", p.map.occ_thresh);
  c.ordered("xmin", p.map.xmin, "xmax", p.map.xmax);
  c.ordered("ymin", p.map.ymin, "ymax", p.map.ymax);
  c.finite("xmin", p.map.xmin);
  c.finite("xmax", p.map.xmax);
  c.finite("ymin", p.map.ymin);
  c.finite("ymax", p.map.ymax);
  return c.errors;
}

}  // namespace slam
}  // namespace coverage_nav
