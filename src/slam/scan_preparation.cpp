#include "coverage_nav/slam/scan_preparation.hpp"

#include <cmath>
#include <sstream>

namespace coverage_nav {
namespace slam {

std::string checkScanLayout(double angle_min, double angle_max, double angle_increment,
                            size_t n_ranges, size_t n_intensities) {
  if (!std::isfinite(angle_min) || !std::isfinite(angle_max) || !std::isfinite(angle_increment))
    return "angle_min, angle_max or angle_increment is not finite";
  if (angle_increment == 0.0) return "angle_increment is 0";
  if (n_ranges == 0) return "no ranges";
  const double span = (angle_max - angle_min) / angle_increment;
  // Beyond a few million beams the count itself is nonsense (and would cost a lot).
  if (span < -1.0 || span > 1e6) return "angle_max - angle_min does not fit angle_increment";
  const double expected = std::round(span) + 1.0;
  if (std::fabs(expected - static_cast<double>(n_ranges)) > 1.0) {
    std::ostringstream s;
    s << "size mismatch: " << n_ranges << " ranges, the angles imply " << expected;
    return s.str();
  }
  if (n_intensities != 0 && n_intensities != n_ranges) {
    std::ostringstream s;
    s << "size mismatch: " << n_intensities << " intensities for " << n_ranges << " ranges";
    return s.str();
  }
  return "";
}

namespace {

std::string checkBand(const RangeScan& scan, double max_range) {
  if (!std::isfinite(scan.angle_min) || !std::isfinite(scan.angle_increment))
    return "angle_min or angle_increment is not finite";
  if (scan.angle_increment == 0.0) return "angle_increment is 0";
  if (scan.ranges.empty()) return "no ranges";
  if (!std::isfinite(scan.range_min) || !std::isfinite(max_range) || scan.range_min < 0.0 ||
      !(max_range > scan.range_min))
    return "range_min / range_max (or maxRange) is not a usable band";
  if (!scan.sensor_pose.isFinite()) return "the sensor pose is not finite";
  return "";
}

}  // namespace

std::string prepareScan(const RangeScan& scan, const RangeLimits& limits, PreparedScan& out) {
  out = PreparedScan{};
  const double max_range = limits.max_range > 0.0 ? limits.max_range : scan.range_max;
  const std::string bad = checkBand(scan, max_range);
  if (!bad.empty()) return bad;
  const double usable = std::min(limits.max_usable_range, max_range);
  out.sensor_pose = scan.sensor_pose;
  size_t nan = 0, near = 0, hits = 0;
  for (size_t i = 0; i < scan.ranges.size(); ++i) {
    const double r = scan.ranges[i];
    const double a = scan.angle_min + static_cast<double>(i) * scan.angle_increment;
    const double c = std::cos(a), s = std::sin(a);
    if (std::isnan(r)) { ++nan; continue; }
    if (r < scan.range_min) { ++near; continue; }  // -inf too: too close to say anything
    if (r >= max_range) {  // +inf too: no return, the beam only says "free up to maxUrange"
      out.beams.push_back({static_cast<float>(usable * c), static_cast<float>(usable * s), false});
      continue;
    }
    ++hits;
    if (r > usable) {  // a far hit: too uncertain to place, still evidence of free space
      out.beams.push_back({static_cast<float>(usable * c), static_cast<float>(usable * s), false});
      continue;
    }
    out.beams.push_back({static_cast<float>(r * c), static_cast<float>(r * s), true});
    out.points.push_back(transformPoint(scan.sensor_pose, Point2{r * c, r * s}));
  }
  if (out.points.empty()) {
    std::ostringstream s;
    s << "no finite return within maxUrange (" << scan.ranges.size() << " beams: " << nan
      << " NaN, " << near << " too close, " << hits << " hits, none within " << usable << " m)";
    out = PreparedScan{};
    return s.str();
  }
  return "";
}

}  // namespace slam
}  // namespace coverage_nav
