#include "coverage_nav/scan_binner.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace coverage_nav {

int ScanParams::size() const {
  if (!(angle_increment > 0.0) || !(angle_max > angle_min)) return 0;
  // The 1e-9 keeps a full circle written as +-pi with increment pi/180 at 360 bins (the
  // division may land a hair above 360, and a 361st bin would never be filled).
  return static_cast<int>(std::ceil((angle_max - angle_min) / angle_increment - 1e-9));
}

float ScanParams::emptyRange() const {
  return use_inf ? std::numeric_limits<float>::infinity() : static_cast<float>(range_max + inf_epsilon);
}

void binScan(const pcl::PointCloud<pcl::PointXYZ>& points, const ScanParams& params, std::vector<float>& ranges) {
  const int n = params.size();
  ranges.assign(n, params.emptyRange());
  if (n == 0) return;
  const double r0 = params.range_min * params.range_min, r1 = params.range_max * params.range_max;
  for (const auto& p : points.points) {
    const double r2 = double(p.x) * p.x + double(p.y) * p.y;
    if (!(r2 >= r0 && r2 <= r1)) continue;  // also drops NaN
    const double angle = std::atan2(double(p.y), double(p.x));
    if (angle < params.angle_min || angle > params.angle_max) continue;
    // The last bin is closed on the right: a point at exactly angle_max belongs to it.
    const int bin = std::min(n - 1, static_cast<int>((angle - params.angle_min) / params.angle_increment));
    if (bin < 0) continue;
    const float r = static_cast<float>(std::sqrt(r2));
    if (r < ranges[bin]) ranges[bin] = r;
  }
}

}  // namespace coverage_nav
