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
  normal_z_ = static_cast<float>(1.0 / std::sqrt(1.0 + plane_.a * plane_.a + plane_.b * plane_.b));
  offset_ = 0.f;
  // Residual of each cell's lowest point: on a tilted cell the lowest z sits on the downhill
  // edge, but its residual to the plane is as small as any other ground point's.
  for (int c : occupied_) residual_[c] = min_z_[c] - static_cast<float>(plane_.height(min_x_[c], min_y_[c]));
  smoothResiduals();
  removeNoiseBias(points, use_candidates ? candidates : nullptr);
}

void GroundEstimator::removeNoiseBias(const pcl::PointCloud<pcl::PointXYZ>& points,
                                      const std::vector<uint8_t>* candidates) {
  // Cell minima sit in the low tail of the range noise, so the ground so far lies ~2 sigma
  // too low and every height reads that much too high (a wall's top leaves the band). The
  // median height of the points near the ground is that bias: remove it. A sample of
  // every 4th point is enough for a median.
  offset_ = 0.f;
  heights_.clear();
  const float near = static_cast<float>(params_.ground_fit_threshold);
  for (std::size_t k = 0; k < points.size(); k += 4) {
    if (candidates && !(*candidates)[k]) continue;
    const auto& p = points.points[k];
    const float h = heightAbove(p.x, p.y, p.z);
    if (std::abs(h) < near) heights_.push_back(h);
  }
  if (heights_.size() < 20) return;
  std::nth_element(heights_.begin(), heights_.begin() + heights_.size() / 2, heights_.end());
  offset_ = heights_[heights_.size() / 2];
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
  // Median of the neighbourhood's ground-like residuals: the foot of an obstacle whose own
  // cell holds no ground still finds the ground beside it, and, unlike their minimum, the
  // median does not add the lowest noise of nine cells (which lifted every height ~4 cm).
  const float tol = static_cast<float>(params_.ground_local_tolerance);
  float near[9];
  for (int c : occupied_) {
    const int i = c % n_, j = c / n_;
    int k = 0;
    for (int dj = -1; dj <= 1; ++dj) {
      for (int di = -1; di <= 1; ++di) {
        const int ii = i + di, jj = j + dj;
        if (ii < 0 || jj < 0 || ii >= n_ || jj >= n_) continue;
        const float r = residual_[jj * n_ + ii];
        if (r <= tol) near[k++] = std::max(r, -tol);  // a pit: clamped
      }
    }
    // No ground in sight (only obstacle sides): trust the plane.
    if (k == 0) {
      scratch_[c] = 0.f;
      continue;
    }
    std::nth_element(near, near + k / 2, near + k);
    scratch_[c] = near[k / 2];
  }
  for (int c : occupied_) residual_[c] = scratch_[c];
}

PlaneHeight GroundEstimator::planeHeight() const {
  return {static_cast<float>(plane_.a), static_cast<float>(plane_.b), static_cast<float>(plane_.c), normal_z_,
          offset_};
}

float GroundEstimator::heightAbove(float x, float y, float z) const {
  // Along the plane's normal, not along z: things stand perpendicular to the ground they
  // stand on, and a pitched robot sees them leaning (z overstates heights by 1 / cos tilt).
  const float base = z - static_cast<float>(plane_.height(x, y));
  const int c = cellIndex(x, y);
  const float local = c < 0 || residual_[c] == kInf ? 0.f : residual_[c];
  return (base - local) * normal_z_ - offset_;
}

}  // namespace coverage_nav
