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

int bearingBin(const ScanParams& params, int n, double bearing) {
  if (n <= 0 || !std::isfinite(bearing)) return -1;
  const double k = std::round((bearing - params.angle_min) / params.angle_increment);
  if (n * params.angle_increment >= 2.0 * M_PI - 1e-9) {
    const double wrapped = std::fmod(k, static_cast<double>(n));
    return static_cast<int>(wrapped < 0.0 ? wrapped + n : wrapped);
  }
  return (k >= 0.0 && k <= n - 1) ? static_cast<int>(k) : -1;
}

namespace {

int binOf(const ScanParams& params, int n, double x, double y) {
  return bearingBin(params, n, std::atan2(y, x));
}

}  // namespace

void binScan(const pcl::PointCloud<pcl::PointXYZ>& points, const ScanParams& params, std::vector<float>& ranges) {
  const int n = params.size();
  ranges.assign(n, params.emptyRange());
  if (n == 0) return;
  const double r0 = params.range_min * params.range_min, r1 = params.range_max * params.range_max;
  for (const auto& p : points.points) {
    const double r2 = double(p.x) * p.x + double(p.y) * p.y;
    if (!(r2 >= r0 && r2 <= r1)) continue;  // also drops NaN
    const int bin = binOf(params, n, p.x, p.y);
    if (bin < 0) continue;
    const float r = static_cast<float>(std::sqrt(r2));
    if (r < ranges[bin]) ranges[bin] = r;
  }
}

void markTooClose(const pcl::PointCloud<pcl::PointXYZ>& points, const ScanParams& params, std::vector<float>& ranges) {
  const int n = std::min<int>(params.size(), static_cast<int>(ranges.size()));
  for (const auto& p : points.points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) continue;
    const int bin = binOf(params, n, p.x, p.y);
    if (bin >= 0) ranges[bin] = -std::numeric_limits<float>::infinity();
  }
}

}  // namespace coverage_nav
