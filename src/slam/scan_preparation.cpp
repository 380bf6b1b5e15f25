#include "coverage_nav/slam/scan_preparation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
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

namespace {

enum class Beam : uint8_t { kSkip, kHit, kNoReturn };

// How far each no-return beam may clear. A short run of them between two hits is a dropout
// (a bin the filter left empty, a dark patch), not an open direction: clearing maxUrange
// along it would cut a free streak through the wall behind. It clears up to the nearer
// of the two hits only.
std::vector<double> clearRanges(const std::vector<Beam>& kind, const std::vector<double>& range,
                                double usable, bool full_circle) {
  constexpr size_t kMaxDropoutRun = 3;
  const size_t n = kind.size();
  std::vector<double> clear(n, usable);
  for (size_t i = 0; i < n; ++i) {
    if (kind[i] != Beam::kNoReturn || (i > 0 && kind[i - 1] == Beam::kNoReturn)) continue;
    if (i == 0 && full_circle && kind[n - 1] == Beam::kNoReturn) continue;  // counted at its start
    size_t len = 0;
    while (len < n && kind[(i + len) % n] == Beam::kNoReturn && (full_circle || i + len < n)) ++len;
    if (len > kMaxDropoutRun || len == n) continue;
    const bool has_before = i > 0 || full_circle, has_after = i + len < n || full_circle;
    if (!has_before || !has_after) continue;
    const size_t before = (i + n - 1) % n, after = (i + len) % n;
    if (kind[before] != Beam::kHit || kind[after] != Beam::kHit) continue;
    const double limit = std::min({range[before], range[after], usable});
    for (size_t k = 0; k < len; ++k) clear[(i + k) % n] = limit;
  }
  return clear;
}

// The weight of hit i as obstacle evidence: the surface through its neighbours' end points
// gives the incidence; the bearing error r * (increment / 2) times its sine along the
// surface is how far in front of the surface the point may sit. Without two neighbouring
// hits on one surface (an edge, a post) there is nothing to judge against: full weight.
float hitWeight(const std::vector<Beam>& kind, const std::vector<double>& range, size_t i,
                const RangeScan& scan, double max_offset, bool full_circle) {
  const size_t n = kind.size();
  if (max_offset <= 0.0 || n < 3) return 1.0f;
  if (!full_circle && (i == 0 || i + 1 == n)) return 1.0f;
  const size_t a = (i + n - 1) % n, b = (i + 1) % n;
  if (kind[a] != Beam::kHit || kind[b] != Beam::kHit) return 1.0f;
  auto end = [&](size_t k) {
    const double th = scan.angle_min + static_cast<double>(k) * scan.angle_increment;
    return Point2{range[k] * std::cos(th), range[k] * std::sin(th)};
  };
  const Point2 pa = end(a), pb = end(b), pi = end(i);
  const double tx = pb.x - pa.x, ty = pb.y - pa.y, tl = std::hypot(tx, ty);
  // Three end points off one line are not one surface (a corner, a depth jump): no judging.
  // (Their spacing is no test: along a grazing wall neighbours are metres apart.)
  const double off_line = std::fabs((pi.x - pa.x) * ty - (pi.y - pa.y) * tx) / tl;
  if (!(tl > 0.0) || off_line > 0.05 + 0.005 * range[i]) return 1.0f;
  const double along = std::fabs((pi.x * tx + pi.y * ty) / (range[i] * tl));  // sin(incidence)
  const double offset = range[i] * 0.5 * std::fabs(scan.angle_increment) * along;
  return offset <= max_offset ? 1.0f : static_cast<float>(max_offset / offset);
}

}  // namespace

std::string prepareScan(const RangeScan& scan, const RangeLimits& limits, PreparedScan& out) {
  out = PreparedScan{};
  const double max_range = limits.max_range > 0.0 ? limits.max_range : scan.range_max;
  const std::string bad = checkBand(scan, max_range);
  if (!bad.empty()) return bad;
  const double usable = std::min(limits.max_usable_range, max_range);
  out.sensor_pose = scan.sensor_pose;
  const size_t n = scan.ranges.size();
  std::vector<Beam> kind(n, Beam::kSkip);
  std::vector<double> range(n, 0.0);
  size_t nan = 0, near = 0, hits = 0;
  for (size_t i = 0; i < n; ++i) {
    const double r = scan.ranges[i];
    range[i] = r;
    if (std::isnan(r)) ++nan;
    else if (r < scan.range_min) ++near;  // -inf too: too close to say anything
    else if (r >= max_range) kind[i] = Beam::kNoReturn;  // +inf too: "free up to maxUrange"
    else kind[i] = Beam::kHit, ++hits;
  }
  const bool full_circle = std::fabs(scan.angle_increment) * static_cast<double>(n) >
                           2.0 * M_PI - 0.5 * std::fabs(scan.angle_increment);
  const std::vector<double> clear = clearRanges(kind, range, usable, full_circle);
  for (size_t i = 0; i < n; ++i) {
    if (kind[i] == Beam::kSkip) continue;
    const double a = scan.angle_min + static_cast<double>(i) * scan.angle_increment;
    const double c = std::cos(a), s = std::sin(a);
    if (kind[i] == Beam::kHit && range[i] <= usable) {
      const float w = hitWeight(kind, range, i, scan, limits.max_bearing_offset, full_circle);
      out.beams.push_back({static_cast<float>(range[i] * c), static_cast<float>(range[i] * s), true, w});
      out.points.push_back(transformPoint(scan.sensor_pose, Point2{range[i] * c, range[i] * s}));
      continue;
    }
    // A far hit is too uncertain to place but still evidence of free space up to maxUrange.
    const double d = kind[i] == Beam::kHit ? usable : clear[i];
    out.beams.push_back({static_cast<float>(d * c), static_cast<float>(d * s), false, 0.0f});
  }
  if (out.points.empty()) {
    std::ostringstream s;
    s << "no finite return within maxUrange (" << n << " beams: " << nan << " NaN, " << near
      << " too close, " << hits << " hits, none within " << usable << " m)";
    out = PreparedScan{};
    return s.str();
  }
  return "";
}

}  // namespace slam
}  // namespace coverage_nav
