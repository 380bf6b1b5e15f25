#include "coverage_nav/ground_estimator.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include <Eigen/Dense>

namespace coverage_nav {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// Small deterministic generator: the same cloud always gives the same plane.
struct XorShift {
  uint32_t s = 2463534242u;
  uint32_t next() {
    s ^= s << 13;
    s ^= s >> 17;
    s ^= s << 5;
    return s;
  }
};

// Plane z = a x + b y + c through three points; false when they are (nearly) collinear.
bool planeThrough(const Eigen::Vector3d& p, const Eigen::Vector3d& q, const Eigen::Vector3d& r,
                  GroundPlane& out) {
  Eigen::Vector3d n = (q - p).cross(r - p);
  if (std::abs(n.z()) < 1e-6 * n.norm() || n.norm() < 1e-9) return false;
  out.a = -n.x() / n.z();
  out.b = -n.y() / n.z();
  out.c = p.z() - out.a * p.x() - out.b * p.y();
  return true;
}

}  // namespace

GroundEstimator::GroundEstimator(const GroundParams& params) : params_(params) {
  n_ = std::max(1, static_cast<int>(std::ceil(2.0 * params_.ground_grid_range / params_.ground_cell_size)));
  inv_cell_ = static_cast<float>(1.0 / params_.ground_cell_size);
  half_ = static_cast<float>(0.5 * n_ * params_.ground_cell_size);
  const std::size_t cells = static_cast<std::size_t>(n_) * n_;
  min_z_.assign(cells, kInf);
  min_x_.assign(cells, 0.f);
  min_y_.assign(cells, 0.f);
  residual_.assign(cells, kInf);
  scratch_.assign(cells, kInf);
}

int GroundEstimator::cellIndex(float x, float y) const {
  // Compare as floats first: casting a far (or NaN) coordinate to int is undefined.
  const float fi = (x + half_) * inv_cell_, fj = (y + half_) * inv_cell_;
  if (!(fi >= 0.f && fj >= 0.f && fi < n_ && fj < n_)) return -1;
  return static_cast<int>(fj) * n_ + static_cast<int>(fi);
}

void GroundEstimator::estimate(const pcl::PointCloud<pcl::PointXYZ>& points, const std::vector<uint8_t>* candidates) {
  // Only the cells touched by the previous cloud need clearing.
  for (int c : occupied_) {
    min_z_[c] = kInf;
    residual_[c] = kInf;
  }
  occupied_.clear();
  const bool use_candidates = candidates && candidates->size() == points.size();
  for (std::size_t k = 0; k < points.size(); ++k) {
    if (use_candidates && !(*candidates)[k]) continue;
    const auto& p = points.points[k];
    const int c = cellIndex(p.x, p.y);
    if (c < 0) continue;
    if (min_z_[c] == kInf) occupied_.push_back(c);
    if (p.z < min_z_[c]) {
      min_z_[c] = p.z;
      min_x_[c] = p.x;
      min_y_[c] = p.y;
    }
  }
  fitPlane();
  // Residual of each cell's lowest point: on a tilted cell the lowest z sits on the downhill
  // edge, but its residual to the plane is as small as any other ground point's.
  for (int c : occupied_) residual_[c] = min_z_[c] - static_cast<float>(plane_.height(min_x_[c], min_y_[c]));
  smoothResiduals();
}

void GroundEstimator::fitPlane() {
  std::vector<Eigen::Vector3d> votes;
  votes.reserve(occupied_.size());
  const double r2 = params_.ground_fit_range * params_.ground_fit_range;
  for (int c : occupied_) {
    if (double(min_x_[c]) * min_x_[c] + double(min_y_[c]) * min_y_[c] <= r2)
      votes.emplace_back(min_x_[c], min_y_[c], min_z_[c]);
  }
  plane_ = GroundPlane();
  if (votes.size() < 3) return;  // too little seen: the robot's own plane z = 0

  const double max_tan = std::tan(params_.max_ground_slope * M_PI / 180.0);
  const double thr = params_.ground_fit_threshold;
  XorShift rng;
  GroundPlane best;
  for (int it = 0; it < params_.ground_ransac_iterations; ++it) {
    GroundPlane cand;
    const auto& p = votes[rng.next() % votes.size()];
    const auto& q = votes[rng.next() % votes.size()];
    const auto& r = votes[rng.next() % votes.size()];
    if (!planeThrough(p, q, r, cand)) continue;
    // The slope tolerance and the wheels on the ground reject walls and roofs.
    if (std::hypot(cand.a, cand.b) > max_tan || std::abs(cand.c) > params_.ground_origin_tolerance) continue;
    for (const auto& v : votes) cand.inliers += std::abs(v.z() - cand.height(v.x(), v.y())) < thr;
    if (cand.inliers > best.inliers) best = cand;
  }
  if (best.inliers < 3) return;

  // Least squares on the inliers: z = a x + b y + c.
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d atb = Eigen::Vector3d::Zero();
  for (const auto& v : votes) {
    if (std::abs(v.z() - best.height(v.x(), v.y())) >= thr) continue;
    const Eigen::Vector3d row(v.x(), v.y(), 1.0);
    ata += row * row.transpose();
    atb += row * v.z();
  }
  const Eigen::Vector3d abc = ata.ldlt().solve(atb);
  plane_ = best;
  if (abc.allFinite() && std::hypot(abc.x(), abc.y()) <= max_tan) {
    plane_.a = abc.x();
    plane_.b = abc.y();
    plane_.c = abc.z();
  }
}

void GroundEstimator::smoothResiduals() {
  // Lowest residual of the 3x3 neighbourhood: the foot of an obstacle whose own cell holds
  // no ground still finds the ground beside it.
  const float tol = static_cast<float>(params_.ground_local_tolerance);
  for (int c : occupied_) {
    const int i = c % n_, j = c / n_;
    float m = kInf;
    for (int dj = -1; dj <= 1; ++dj) {
      for (int di = -1; di <= 1; ++di) {
        const int ii = i + di, jj = j + dj;
        if (ii < 0 || jj < 0 || ii >= n_ || jj >= n_) continue;
        m = std::min(m, residual_[jj * n_ + ii]);
      }
    }
    // No ground in sight (only obstacle sides): trust the plane. A pit: clamp.
    scratch_[c] = m > tol ? 0.f : std::max(m, -tol);
  }
  for (int c : occupied_) residual_[c] = scratch_[c];
}

float GroundEstimator::heightAbove(float x, float y, float z) const {
  const float base = z - static_cast<float>(plane_.height(x, y));
  const int c = cellIndex(x, y);
  if (c < 0 || residual_[c] == kInf) return base;
  return base - residual_[c];
}

}  // namespace coverage_nav
