#include "coverage_nav/terrain_tracer.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>

namespace coverage_nav {

namespace {

constexpr float kNan = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr int kSamplesPerRow = 32;  // returns per row that give the cone's axis and angle
constexpr float kFootWindow = 1.0f;  // m, wider than a berm's face (0.3 m high at 37 deg: 0.4 m)

// Median of the first n values (reorders them).
float medianOf(float* v, int n) {
  std::nth_element(v, v + n / 2, v + n);
  return v[n / 2];
}

}  // namespace

void RangeImageGeometry::read(const pcl::PointCloud<pcl::PointXYZ>& cloud, const std::vector<uint8_t>& valid) {
  const int w = static_cast<int>(cloud.width), h = static_cast<int>(cloud.height);
  cos_half.assign(h, kNan);
  azimuth.assign(w, kNan);
  rows_up.clear();
  samples_.resize(static_cast<std::size_t>(h) * kSamplesPerRow);
  counts_.assign(h, 0);
  const int stride = std::max(1, w / kSamplesPerRow);
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w && counts_[r] < kSamplesPerRow; c += stride) {
      const std::size_t i = static_cast<std::size_t>(r) * w + c;
      if (!valid[i]) continue;
      const auto& p = cloud.points[i];
      samples_[r * kSamplesPerRow + counts_[r]++] = Eigen::Vector3f(p.x, p.y, p.z).normalized();
    }
  }
  readAxis(h);
  float proj[kSamplesPerRow];
  for (int r = 0; r < h; ++r) {
    const int n = counts_[r];
    if (n == 0) continue;
    for (int k = 0; k < n; ++k) proj[k] = samples_[r * kSamplesPerRow + k].dot(axis);
    cos_half[r] = medianOf(proj, n);
    rows_up.push_back(r);
  }
  std::sort(rows_up.begin(), rows_up.end(), [this](int a, int b) { return cos_half[a] < cos_half[b]; });
  // A column's azimuth: that of its first return (every beam of a column fires together).
  for (int c = 0; c < w; ++c) {
    for (int r = 0; r < h; ++r) {
      const std::size_t i = static_cast<std::size_t>(r) * w + c;
      if (!valid[i]) continue;
      azimuth[c] = std::atan2(cloud.points[i].y, cloud.points[i].x);
      break;
    }
  }
}

void RangeImageGeometry::readAxis(int rows) {
  Eigen::Vector3f sum = Eigen::Vector3f::Zero();
  for (int r = 0; r < rows; ++r) {
    const int n = counts_[r];
    if (n < 8) continue;
    const Eigen::Vector3f* d = &samples_[r * kSamplesPerRow];
    Eigen::Vector3f mean = Eigen::Vector3f::Zero();
    for (int k = 0; k < n; ++k) mean += d[k];
    mean /= float(n);
    Eigen::Matrix3f cov = Eigen::Matrix3f::Zero();
    for (int k = 0; k < n; ++k) cov += (d[k] - mean) * (d[k] - mean).transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f> eig(cov);
    const Eigen::Vector3f ev = eig.eigenvalues();
    // Returns round the circle: two large eigenvalues and a small one (the axis); on a short
    // arc the plane is not fixed.
    if (!(ev(1) > 0.05f * float(n) && ev(0) < 0.1f * ev(1))) continue;
    Eigen::Vector3f a = eig.eigenvectors().col(0);
    sum += float(n) * (a.z() < 0.f ? -a : a);
  }
  axis = sum.norm() > 0.f ? Eigen::Vector3f(sum.normalized()) : Eigen::Vector3f(Eigen::Vector3f::UnitZ());
}

// The direction on the row's cone at the column's azimuth a: with u = (cos a, sin a, 0),
// d = cos(e) u + sin(e) z and A cos e + B sin e = cos_half, A = axis . u, B = axis . z.
Eigen::Vector3f RangeImageGeometry::direction(int row, int column) const {
  const float a = azimuth[column];
  const float A = axis.x() * std::cos(a) + axis.y() * std::sin(a), B = axis.z();
  const float e = std::atan2(B, A) - std::acos(std::clamp(cos_half[row] / std::hypot(A, B), -1.f, 1.f));
  return Eigen::Vector3f(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
}

TerrainTracer::TerrainTracer(const TerrainParams& params, double min_obstacle_height)
    : params_(params),
      max_rise_per_m_(static_cast<float>(std::tan(params.max_terrain_slope * M_PI / 180.0))),
      min_obstacle_height_(static_cast<float>(min_obstacle_height)) {}

void TerrainTracer::trace(const RangeImageGeometry& geometry, int width, const std::vector<uint8_t>& state,
                          const std::vector<float>& height, const std::vector<float>& range) {
  ground_.assign(state.size(), 0.f);
  is_ground_.assign(state.size(), 0);
  const float tol = static_cast<float>(params_.terrain_step_tolerance);
  for (int c = 0; c < width; ++c) {
    // The robot stands on the plane: the trace starts under it.
    float r_g = 0.f, h_g = 0.f;
    // Behind an obstacle the ground is in its shadow: the slope allowance stops at the
    // obstacle (else a far wall seen over a box, one beam high, climbs in as ground).
    float r_seen = kInf;
    recent_.assign(1, {0.f, 0.f});
    for (int row : geometry.rows_up) {
      const std::size_t i = static_cast<std::size_t>(row) * width + c;
      if (state[i] != kCandidate && state[i] != kVertical) continue;
      const float r = range[i], h = height[i];
      const float run = std::max(std::min(r, r_seen) - r_g, 0.f);
      if (state[i] == kCandidate && h - h_g <= max_rise_per_m_ * run + tol) {
        recent_.push_back({r, h});
        is_ground_[i] = 1;
        ground_[i] = h;
        r_g = r;
        h_g = h;
        r_seen = kInf;
      } else {
        ground_[i] = std::min(h_g, footBelow(r));  // a face: measured from the ground at its foot
        // Only a structure casts the shadow: a lone return (dust that outlier removal
        // kept) must not turn the ramp behind it into obstacles.
        if (state[i] == kVertical && h - h_g >= min_obstacle_height_) r_seen = std::min(r_seen, r);
      }
    }
  }
}

// The lowest ground within kFootWindow before range r: the foot of a face. The last ground
// return alone may lie on the face's lower part already (a berm's face is sampled by two or
// three beams), and heights from there understate the face.
float TerrainTracer::footBelow(float r) const {
  float foot = kInf;
  for (auto it = recent_.rbegin(); it != recent_.rend() && r - it->first <= kFootWindow; ++it)
    foot = std::min(foot, it->second);
  return foot;
}

}  // namespace coverage_nav
