#include "coverage_nav/dropoff_detector.h"

#include <algorithm>
#include <cmath>

namespace coverage_nav {

namespace {

inline float horizontal(const Eigen::Vector3f& p) { return std::hypot(p.x(), p.y()); }

inline bool isReturn(const pcl::PointXYZ& q) {
  return std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z) && (q.x != 0.f || q.y != 0.f || q.z != 0.f);
}

}  // namespace

DropoffDetector::DropoffDetector(const TerrainParams& params)
    : params_(params), max_slope_(static_cast<float>(std::tan(params.max_terrain_slope * M_PI / 180.0))) {}

// Slope of the ground falling to G (0 when it rises or is level): from the farthest-back
// ground return within the window
// (a longer base than the last pair: range noise over 0.4 m is a 2-3 deg slope).
float DropoffDetector::slopeBehind(float r_g, float h_g) const {
  const float window = static_cast<float>(params_.drop_slope_window);
  for (const auto& s : column_) {
    if (r_g - s.r > window) continue;
    if (r_g - s.r < 0.5f * window) break;  // too short a base: flat
    // A rising continuation is never needed to find a fall, and one noisy return on a
    // rise (dust kept by outlier removal) raised the prediction into a false edge.
    return std::clamp((h_g - s.h) / (r_g - s.r), -max_slope_, 0.f);
  }
  return 0.f;
}

void DropoffDetector::detect(const pcl::PointCloud<pcl::PointXYZ>& cloud, const RangeImageGeometry& geometry,
                             const Eigen::Isometry3f& sensor_to_target, const PlaneHeight& plane,
                             const std::vector<Eigen::Vector3f>& base, const std::vector<uint8_t>& state,
                             const std::vector<uint8_t>& is_ground, float max_range) {
  edges_.clear();
  const int w = static_cast<int>(cloud.width);
  const Eigen::Vector3f origin = sensor_to_target.translation();
  const Eigen::Matrix3f rot = sensor_to_target.linear();
  const float h_origin = plane(origin), r_origin = horizontal(origin);
  const float min_depth = static_cast<float>(params_.drop_min_depth);
  const float judge_range = static_cast<float>(params_.drop_max_range);
  for (int c = 0; c < w; ++c) {
    if (!std::isfinite(geometry.azimuth[c])) continue;
    column_.clear();
    Eigen::Vector3f g_point;
    for (int row : geometry.rows_up) {
      const std::size_t i = static_cast<std::size_t>(row) * w + c;
      if (!column_.empty()) {
        // The ray of this pixel (exact where it returned), and the ground predicted along it.
        const pcl::PointXYZ& q = cloud.points[i];
        const bool hit = isReturn(q);
        const Eigen::Vector3f d =
            rot * (hit ? Eigen::Vector3f(q.x, q.y, q.z).normalized() : geometry.direction(row, c));
        const float dh = plane(origin + d) - h_origin, dr = std::hypot(d.x(), d.y());
        const GroundSample& g = column_.back();
        const float slope = slopeBehind(g.r, g.h);
        // h_origin + s dh = g.h + slope (r_origin + s dr - g.r), solved for s.
        const float closing = dh - slope * dr;
        const float s_exp = closing < 0.f ? (g.h + slope * (r_origin - g.r) - h_origin) / closing : -1.f;
        if (s_exp > 0.f && s_exp <= judge_range) {
          if (state[i] == kBody) continue;  // the robot's own body blocked it: says nothing
          const float s = hit ? std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z) : max_range;
          const Eigen::Vector3f p = origin + s * d;  // where the ray ended
          const float depth = g.h + slope * (horizontal(p) - g.r) - plane(p);
          if (depth >= min_depth) {
            edges_.push_back({g_point, depth, s_exp});
            break;  // one edge per column: beyond it the prediction has no ground to start from
          }
        }
      }
      if (state[i] != kNoPoint && is_ground[i]) {
        g_point = base[i];
        column_.push_back({horizontal(base[i]), plane(base[i])});
      }
    }
  }
}

}  // namespace coverage_nav
