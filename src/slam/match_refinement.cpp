// Below the lattice: Gauss-Newton on exact point-to-line distances. The grid supplies, per
// cell, the nearest reference point and its line's normal (a likelihood-field lookup, no
// search), so each iteration re-associates every scan point in O(1), ICP-like. The
// interpolated grid is not differentiated: piecewise-bilinear values have their extrema at
// cell centres and the smoothed peak is flat, which would pull poses onto the lattice.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "coverage_nav/slam/scan_matcher.hpp"

namespace coverage_nav {
namespace slam {

namespace {

constexpr int kIterations = 15;
// Std dev (m) of one matched point about its line, correlations between neighbouring beams
// included: it turns the normal equations into an information matrix.
constexpr double kPointSigma = 0.05;
// Bounds of the reported standard deviations.
constexpr double kMinSigmaXY = 0.003, kMinSigmaYaw = 0.001;
constexpr double kMaxSigmaXY = 2.0, kMaxSigmaYaw = 0.5;

struct NormalEquations {
  Matrix3 h = Matrix3::Zero();
  Vector3 g = Vector3::Zero();
  int used = 0;
};

double huberWeight(double r, double delta) {
  const double a = std::fabs(r);
  return a <= delta ? 1.0 : delta / a;
}

// Point-to-line residuals where the reference has a line, point-to-point elsewhere.
NormalEquations accumulate(const LikelihoodGrid& grid, const std::vector<Point2>& points,
                           const Pose2D& pose, double max_distance, double huber) {
  NormalEquations ne;
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  const double max2 = max_distance * max_distance;
  for (const Point2& p : points) {
    const Point2 q = transformPoint(pose, p);
    const int k = grid.nearest(grid.cellX(q.x), grid.cellY(q.y));
    if (k < 0) continue;  // no reference near: a part of the world the reference never saw
    const LikelihoodGrid::Shape shape = grid.shape(k);
    if (shape == LikelihoodGrid::Shape::kNone) continue;
    const Point2& ref = grid.anchor(k);
    const double dx = q.x - ref.x, dy = q.y - ref.y;
    if (dx * dx + dy * dy > max2) continue;
    const double tx = -s * p.x - c * p.y, ty = c * p.x - s * p.y;  // d q / d yaw
    if (shape == LikelihoodGrid::Shape::kLine) {
      const Point2& n = grid.normal(k);
      const double r = n.x * dx + n.y * dy;
      const Vector3 j(n.x, n.y, n.x * tx + n.y * ty);
      const double w = huberWeight(r, huber);
      ne.h.noalias() += w * j * j.transpose();
      ne.g.noalias() += w * r * j;
    } else {
      const double w = huberWeight(std::hypot(dx, dy), huber);
      const Vector3 jx(1.0, 0.0, tx), jy(0.0, 1.0, ty);
      ne.h.noalias() += w * (jx * jx.transpose() + jy * jy.transpose());
      ne.g.noalias() += w * (dx * jx + dy * jy);
    }
    ++ne.used;
  }
  return ne;
}

// Association radius: what the lattice can leave (a cell and a yaw step at 10 m) plus noise.
double associationRadius(const LikelihoodGrid& grid) { return 2.0 * grid.resolution() + 0.05; }

}  // namespace

double meanResponse(const LikelihoodGrid& grid, const std::vector<Point2>& points,
                    const Pose2D& pose) {
  if (points.empty()) return 0.0;
  double sum = 0.0;
  for (const Point2& p : points) {
    const Point2 q = transformPoint(pose, p);
    sum += grid.interpolate(q.x, q.y);
  }
  return sum / static_cast<double>(points.size());
}

Pose2D refinePose(const LikelihoodGrid& grid, const std::vector<Point2>& points,
                  const Pose2D& start, double max_shift, double max_turn) {
  Pose2D pose = start;
  const double radius = associationRadius(grid), huber = 0.5 * grid.resolution();
  for (int it = 0; it < kIterations; ++it) {
    const NormalEquations ne = accumulate(grid, points, pose, radius, huber);
    if (ne.used < 3) return start;
    Matrix3 damped = ne.h;
    // A little damping keeps directions the geometry leaves free (corridors) in place.
    damped.diagonal() += 1e-3 * ne.h.diagonal() + Vector3::Constant(1e-6);
    const Vector3 step = damped.ldlt().solve(-ne.g);
    if (!step.allFinite()) return start;
    pose = {pose.x + step(0), pose.y + step(1), normalizeAngle(pose.yaw + step(2))};
    if (step.head<2>().norm() < 1e-5 && std::fabs(step(2)) < 1e-6) break;
  }
  const bool stayed = std::hypot(pose.x - start.x, pose.y - start.y) <= max_shift &&
                      std::fabs(angleDiff(pose.yaw, start.yaw)) <= max_turn;
  return stayed ? pose : start;
}

Matrix3 matchCovariance(const LikelihoodGrid& grid, const std::vector<Point2>& points,
                        const Pose2D& pose, double /*smear*/) {
  const NormalEquations ne =
      accumulate(grid, points, pose, associationRadius(grid), 0.5 * grid.resolution());
  // Least-squares information of the point distances; nothing seen along a direction
  // (a featureless corridor) leaves it at the bound of the largest plausible error.
  Matrix3 info = ne.h / (kPointSigma * kPointSigma);
  info.diagonal() += Vector3(1.0 / (kMaxSigmaXY * kMaxSigmaXY), 1.0 / (kMaxSigmaXY * kMaxSigmaXY),
                             1.0 / (kMaxSigmaYaw * kMaxSigmaYaw));
  Matrix3 cov = info.inverse();
  cov.diagonal() += Vector3(kMinSigmaXY * kMinSigmaXY, kMinSigmaXY * kMinSigmaXY,
                            kMinSigmaYaw * kMinSigmaYaw);
  return 0.5 * (cov + cov.transpose());
}

}  // namespace slam
}  // namespace coverage_nav
