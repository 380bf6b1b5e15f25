#include "coverage_nav/virtual_boundary.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace coverage_nav {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// Proper or touching intersection of segments [p, p2] and [q, q2].
bool segmentsIntersect(const Eigen::Vector2d& p, const Eigen::Vector2d& p2, const Eigen::Vector2d& q,
                       const Eigen::Vector2d& q2) {
  const Eigen::Vector2d r = p2 - p, s = q2 - q;
  const double d = cross(r, s);
  const double eps = 1e-12 * (r.squaredNorm() + s.squaredNorm());
  if (std::abs(d) <= eps) {  // parallel: only collinear overlap counts
    if (std::abs(cross(q - p, r)) > 1e-9 * r.norm()) return false;
    const double t0 = (q - p).dot(r) / r.squaredNorm(), t1 = (q2 - p).dot(r) / r.squaredNorm();
    return std::max(t0, t1) >= 0.0 && std::min(t0, t1) <= 1.0;
  }
  const double t = cross(q - p, s) / d, u = cross(q - p, r) / d;
  return t >= 0.0 && t <= 1.0 && u >= 0.0 && u <= 1.0;
}

// Parameter t on the segment [a, b] where the ray origin + s dir meets it, s >= 0; -1 if not.
double rayHitsSegment(const Eigen::Vector2d& origin, const Eigen::Vector2d& dir, const Eigen::Vector2d& a,
                      const Eigen::Vector2d& b) {
  const Eigen::Vector2d e = b - a;
  const double d = cross(dir, e);
  if (std::abs(d) < 1e-12) return -1.0;  // parallel: a grazing wall is not seen
  const Eigen::Vector2d w = a - origin;
  const double s = cross(w, e) / d;
  const double t = cross(w, dir) / d;
  if (s < 0.0 || t < 0.0 || t > 1.0) return -1.0;
  return s;
}

}  // namespace

bool validatePolygon(Polygon2& poly, std::string& why) {
  if (poly.size() >= 2 && (poly.front() - poly.back()).norm() < 1e-9) poly.pop_back();
  if (poly.size() < 3) {
    why = "polygon has " + std::to_string(poly.size()) + " vertices, needs at least 3";
    return false;
  }
  for (const auto& v : poly) {
    if (!v.allFinite()) {
      why = "polygon has a non-finite vertex";
      return false;
    }
  }
  double area2 = 0.0;
  const std::size_t n = poly.size();
  for (std::size_t i = 0; i < n; ++i) area2 += cross(poly[i], poly[(i + 1) % n]);
  if (std::abs(area2) < 1e-9) {
    why = "polygon has zero area";
    return false;
  }
  // O(n^2) over non-adjacent edge pairs: areas are hand-drawn, tens of vertices.
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const bool adjacent = j == i + 1 || (i == 0 && j == n - 1);
      if (adjacent) {
        // Adjacent edges share a vertex; they may only overlap if they fold back on themselves.
        const Eigen::Vector2d a = poly[(i + 1) % n] - poly[i], b = poly[(j + 1) % n] - poly[j];
        if (std::abs(cross(a, b)) < 1e-12 * (a.squaredNorm() + b.squaredNorm()) && a.dot(b) < 0.0) {
          why = "polygon folds back on itself at vertex " + std::to_string(j == i + 1 ? j : i);
          return false;
        }
        continue;
      }
      if (segmentsIntersect(poly[i], poly[(i + 1) % n], poly[j], poly[(j + 1) % n])) {
        why = "polygon edges " + std::to_string(i) + " and " + std::to_string(j) + " intersect";
        return false;
      }
    }
  }
  return true;
}

double rayPolygonDistance(const Polygon2& poly, const Eigen::Vector2d& origin, const Eigen::Vector2d& dir) {
  double best = kInf;
  const std::size_t n = poly.size();
  for (std::size_t i = 0; i < n; ++i) {
    const double s = rayHitsSegment(origin, dir, poly[i], poly[(i + 1) % n]);
    if (s >= 0.0 && s < best) best = s;
  }
  return best;
}

void VirtualBoundary::boundScan(const ScanParams& params, const Pose2& robot, std::vector<float>& ranges) const {
  if (!hasPolygon()) return;
  const Eigen::Vector2d origin(robot.x, robot.y);
  const int n = std::min<int>(params.size(), static_cast<int>(ranges.size()));
  for (int i = 0; i < n; ++i) {
    const double a = robot.yaw + params.angle_min + i * params.angle_increment;
    const double v = rayPolygonDistance(poly_, origin, Eigen::Vector2d(std::cos(a), std::sin(a)));
    if (v > params.range_max) continue;  // out of range (or no wall): measured range stays
    const float wall = static_cast<float>(std::max(v + offset_, params.range_min));
    // NaN or +inf measured ranges compare false / greater: the wall replaces them; -inf
    // (too close: an obstacle in the body filter's padding) is nearer than any wall.
    if (!(ranges[i] <= wall)) ranges[i] = wall;
  }
}

void VirtualBoundary::wallPoints(const ScanParams& params, const Pose2& robot, const std::vector<float>& bounded,
                                 double spacing, pcl::PointCloud<pcl::PointXYZ>& out) const {
  out.clear();
  if (!hasPolygon() || !(spacing > 0.0)) return;
  const double c = std::cos(robot.yaw), s = std::sin(robot.yaw);
  const Eigen::Vector2d origin(robot.x, robot.y);
  const int bins = std::min<int>(params.size(), static_cast<int>(bounded.size()));
  const std::size_t n = poly_.size();
  const double rmax2 = params.range_max * params.range_max;
  for (std::size_t e = 0; e < n; ++e) {
    const Eigen::Vector2d a = poly_[e], b = poly_[(e + 1) % n];
    const double len = (b - a).norm();
    // Skip edges whose nearest point lies out of range.
    const double t_near = std::clamp((origin - a).dot(b - a) / (len * len), 0.0, 1.0);
    if ((a + t_near * (b - a) - origin).squaredNorm() > rmax2) continue;
    const int steps = std::max(1, static_cast<int>(std::ceil(len / spacing)));
    for (int k = 0; k <= steps; ++k) {
      const Eigen::Vector2d w = a + (b - a) * (double(k) / steps) - origin;
      const double r = w.norm();
      if (r > params.range_max || r < params.range_min) continue;
      // Into the robot frame, then the occlusion test against the bounded scan.
      const double x = c * w.x() + s * w.y(), y = -s * w.x() + c * w.y();
      const double ang = std::atan2(y, x);
      const int bin = bearingBin(params, bins, ang);
      if (bin < 0) continue;
      // Tolerance: half a bin's arc (the sample sits off the beam axis) plus the spacing.
      if (r > bounded[bin] + spacing + r * params.angle_increment) continue;
      out.push_back(pcl::PointXYZ(static_cast<float>(x), static_cast<float>(y), 0.f));
    }
  }
  out.width = static_cast<uint32_t>(out.size());
  out.height = 1;
}

}  // namespace coverage_nav
