#include "coverage_nav/cloud_filter.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace coverage_nav {

namespace {

inline float norm3(const pcl::PointXYZ& p) { return std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z); }

inline bool similarRange(float r, float rn, const CloudFilterParams& p) {
  return std::abs(r - rn) <= p.outlier_range_tolerance + p.outlier_range_ratio * r;
}

// Organized cloud: rows are beams (rings), columns azimuths that wrap around.
void removeIsolatedOrganized(const Cloud& cloud, const CloudFilterParams& p, std::vector<uint8_t>& mask) {
  const int h = static_cast<int>(cloud.height), w = static_cast<int>(cloud.width);
  // Reused between clouds: fresh large buffers cost page faults on every cloud.
  static thread_local std::vector<float> range;
  static thread_local std::vector<uint8_t> keep;
  range.resize(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) range[i] = mask[i] ? norm3(cloud.points[i]) : 0.f;
  keep = mask;
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      const int idx = r * w + c;
      if (!mask[idx]) continue;
      int found = 0;
      for (int dr = -1; dr <= 1 && found < p.outlier_min_neighbors; ++dr) {
        const int rr = r + dr;
        if (rr < 0 || rr >= h) continue;
        for (int dc = -1; dc <= 1; ++dc) {
          if (dr == 0 && dc == 0) continue;
          const int cc = (c + dc + w) % w;
          const int n = rr * w + cc;
          if (mask[n] && similarRange(range[idx], range[n], p)) ++found;
        }
      }
      if (found < p.outlier_min_neighbors) keep[idx] = 0;
    }
  }
  mask.swap(keep);
}

// Unorganized cloud: count points in the 27 voxels around each one. Beyond
// outlier_max_range the beams are farther apart than the voxel, so the test would remove
// every real far return: those points are kept untested.
void removeIsolatedUnorganized(const Cloud& cloud, const CloudFilterParams& p, std::vector<uint8_t>& mask) {
  const float inv = static_cast<float>(1.0 / p.outlier_radius);
  static thread_local VoxelHash hash;  // reused between clouds
  hash.reset(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (!mask[i]) continue;
    const auto& q = cloud.points[i];
    bool inserted;
    ++hash.value(hash.slot(VoxelHash::key(q.x, q.y, q.z, inv), inserted));
  }
  const float max_r = static_cast<float>(p.outlier_max_range);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (!mask[i]) continue;
    const auto& q = cloud.points[i];
    if (norm3(q) > max_r) continue;
    const int ix = static_cast<int>(std::floor(q.x * inv)), iy = static_cast<int>(std::floor(q.y * inv)),
              iz = static_cast<int>(std::floor(q.z * inv));
    uint32_t count = 0;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) count += hash.find(VoxelHash::key(ix + dx, iy + dy, iz + dz), 0);
    if (count < static_cast<uint32_t>(p.outlier_min_neighbors) + 1) mask[i] = 0;  // +1: itself
  }
}

// Keeps one point per cell of `hash` (2-D when flat): the one nearest the robot, so that a
// scan binned from the result keeps the nearest return of every direction.
void voxelNearest(const Cloud& in, float size, bool flat, VoxelHash& hash, Cloud& out) {
  // A size of 0 turns the grid off; a tiny one still works (keys hold +-2^20 cells).
  const float inv = size > 0.f ? 1.f / size : 1e4f;
  hash.reset(in.size());
  out.clear();
  for (std::size_t i = 0; i < in.size(); ++i) {
    const auto& q = in.points[i];
    const uint64_t k = VoxelHash::key(q.x, q.y, flat ? 0.f : q.z, inv);
    bool inserted;
    const std::size_t s = hash.slot(k, inserted);
    if (inserted) {
      hash.value(s) = static_cast<uint32_t>(out.size());
      out.push_back(pcl::PointXYZ(q.x, q.y, flat ? 0.f : q.z));
      continue;
    }
    auto& kept = out.points[hash.value(s)];
    if (q.x * q.x + q.y * q.y < kept.x * kept.x + kept.y * kept.y) kept = pcl::PointXYZ(q.x, q.y, flat ? 0.f : q.z);
  }
  out.width = static_cast<uint32_t>(out.size());
  out.height = 1;
  out.is_dense = true;
}

// Points with a finite, non-zero position: returns at any range (zero is ouster's "none").
std::size_t countReturns(const Cloud& cloud) {
  std::size_t n = 0;
  for (const auto& q : cloud.points)
    n += std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z) && (q.x != 0.f || q.y != 0.f || q.z != 0.f);
  return n;
}

bool organized(const Cloud& cloud) {
  return cloud.height > 1 && static_cast<std::size_t>(cloud.width) * cloud.height == cloud.size();
}

}  // namespace

std::vector<uint8_t> validMask(const Cloud& cloud, double min_range, double max_range) {
  std::vector<uint8_t> mask;
  validMask(cloud, min_range, max_range, mask);
  return mask;
}

void validMask(const Cloud& cloud, double min_range, double max_range, std::vector<uint8_t>& mask) {
  mask.resize(cloud.size());
  const float r0 = static_cast<float>(min_range * min_range), r1 = static_cast<float>(max_range * max_range);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const auto& q = cloud.points[i];
    const float r2 = q.x * q.x + q.y * q.y + q.z * q.z;  // NaN fails both comparisons
    mask[i] = r2 >= r0 && r2 <= r1 && r2 > 0.f;
  }
}

void removeIsolated(const Cloud& cloud, const CloudFilterParams& p, std::vector<uint8_t>& mask) {
  if (p.outlier_min_neighbors <= 0 || cloud.empty()) return;
  if (organized(cloud))
    removeIsolatedOrganized(cloud, p, mask);
  else
    removeIsolatedUnorganized(cloud, p, mask);
}

bool inBody(const CloudFilterParams& p, float x, float y, float z) {
  const double pad = p.footprint_padding;
  return x >= p.body_min_x - pad && x <= p.body_max_x + pad && y >= p.body_min_y - pad &&
         y <= p.body_max_y + pad && z >= p.body_min_z && z <= p.body_max_z;
}

bool inBodyPadding(const CloudFilterParams& p, float x, float y, float z) {
  const bool bare = x >= p.body_min_x && x <= p.body_max_x && y >= p.body_min_y && y <= p.body_max_y;
  return !bare && inBody(p, x, y, z);
}

CloudFilter::CloudFilter(const CloudFilterParams& params)
    : params_(params), ground_(params.ground), tracer_(params.terrain, params.min_obstacle_height), drops_(params.terrain) {}

void CloudFilter::transformAndCrop(const Cloud& in, const Eigen::Isometry3f& sensor_to_target,
                                   const std::vector<uint8_t>& mask, FilterStages* stages) {
  const Eigen::Matrix3f rot = sensor_to_target.linear();
  const Eigen::Vector3f t = sensor_to_target.translation();
  base_.resize(in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    if (!mask[i]) continue;
    const auto& q = in.points[i];
    base_[i] = rot * Eigen::Vector3f(q.x, q.y, q.z) + t;
  }
  const std::vector<uint8_t>& vertical = verticalMask(in, mask);
  cropped_.clear();
  candidates_.clear();
  source_.clear();
  padding_.clear();
  state_.assign(in.size(), kNoPoint);
  cropped_.reserve(in.size());
  candidates_.reserve(in.size());
  if (stages) stages->valid.clear();
  for (std::size_t i = 0; i < in.size(); ++i) {
    if (!mask[i]) continue;
    ++counts_.valid;
    if (stages) stages->valid.push_back(in.points[i]);
    const Eigen::Vector3f& b = base_[i];
    if (inBody(params_, b.x(), b.y(), b.z())) {
      state_[i] = kBody;
      if (inBodyPadding(params_, b.x(), b.y(), b.z())) padding_.push_back(pcl::PointXYZ(b.x(), b.y(), b.z()));
      continue;
    }
    cropped_.push_back(pcl::PointXYZ(b.x(), b.y(), b.z()));
    candidates_.push_back(vertical.empty() || !vertical[i]);
    source_.push_back(static_cast<uint32_t>(i));
    state_[i] = candidates_.back() ? kCandidate : kVertical;
  }
  counts_.cropped = cropped_.size();
}

// Organized clouds: a return whose neighbour in the same column (the next valid beam above or
// below) sits at nearly the same horizontal distance but clearly higher or lower belongs to a
// vertical structure. Empty when the cloud is unorganized.
const std::vector<uint8_t>& CloudFilter::verticalMask(const Cloud& in, const std::vector<uint8_t>& mask) {
  std::vector<uint8_t>& vertical = vertical_;
  vertical.clear();
  const std::size_t w = in.width, h = in.height;
  if (h < 2 || w * h != in.size()) return vertical;
  vertical.assign(in.size(), 0);
  const float step = static_cast<float>(params_.ground.ground_max_step);
  const float slope = static_cast<float>(std::tan(params_.ground.ground_max_step_angle * M_PI / 180.0));
  // Neighbours are the next valid beams of the column: a dust return dropped between two
  // beams of a wall must not leave the wall's foot unmarked (it then climbs in as ground).
  for (std::size_t c = 0; c < w; ++c) {
    std::size_t j = in.size();  // the previous valid beam of this column
    for (std::size_t r = 0; r < h; ++r) {
      const std::size_t i = r * w + c;
      if (!mask[i]) continue;
      if (j < in.size()) {
        const Eigen::Vector3f d = base_[i] - base_[j];
        const float dz = std::abs(d.z());
        if (dz > step && dz > slope * std::hypot(d.x(), d.y())) vertical[i] = vertical[j] = 1;
      }
      j = i;
    }
  }
  return vertical;
}

// Organized clouds: the terrain-following ground per column, then the drop-offs beyond it.
void CloudFilter::traceTerrain(const Cloud& in, const Eigen::Isometry3f& sensor_to_target) {
  geometry_.read(in, mask_);
  const PlaneHeight plane = ground_.planeHeight();
  plane_height_.resize(in.size());
  range_.resize(in.size());
  for (uint32_t i : source_) {
    plane_height_[i] = plane(base_[i]);
    range_[i] = std::hypot(base_[i].x(), base_[i].y());
  }
  tracer_.trace(geometry_, static_cast<int>(in.width), state_, plane_height_, range_);
  drops_.detect(in, geometry_, sensor_to_target, plane, base_, state_, tracer_.isGround(),
                static_cast<float>(params_.max_range));
  counts_.drop_edges = drops_.edges().size();
}

// Height above the local ground of cropped_ point k: the terrain trace's where there is one.
float CloudFilter::heightOfCropped(std::size_t k) const {
  if (!traced_) {
    const auto& q = cropped_.points[k];
    return ground_.heightAbove(q.x, q.y, q.z);
  }
  const uint32_t i = source_[k];
  return plane_height_[i] - tracer_.ground()[i];
}

// A drop-off reads as a low obstacle standing on the last ground before the edge: in the
// height band (twice its floor above that ground), so /scan, /points_2d and the costmaps see it.
void CloudFilter::addDropEdges() {
  const float lift = static_cast<float>(2.0 * params_.min_obstacle_height);
  for (const DropEdge& e : drops_.edges()) band_.push_back(pcl::PointXYZ(e.ground.x(), e.ground.y(), e.ground.z() + lift));
}

void CloudFilter::filter(const Cloud& sensor_cloud, const Eigen::Isometry3f& sensor_to_target, Cloud& obstacles,
                         Cloud& flat, FilterStages* stages) {
  counts_ = FilterCounts();
  counts_.input = sensor_cloud.size();
  std::vector<uint8_t>& mask = mask_;
  validMask(sensor_cloud, params_.min_range, params_.max_range, mask);
  if (params_.outlier_removal) removeIsolated(sensor_cloud, params_, mask);

  transformAndCrop(sensor_cloud, sensor_to_target, mask, stages);
  ground_.estimate(cropped_, &candidates_);
  traced_ = organized(sensor_cloud);
  if (traced_) traceTerrain(sensor_cloud, sensor_to_target);
  Cloud& band = band_;
  band.clear();
  band.reserve(cropped_.size());
  const float h0 = static_cast<float>(params_.min_obstacle_height), h1 = static_cast<float>(params_.max_obstacle_height);
  if (stages) stages->ground.clear();
  for (std::size_t k = 0; k < cropped_.size(); ++k) {
    const auto& q = cropped_.points[k];
    const float h = heightOfCropped(k);
    if (h >= h0 && h <= h1) band.push_back(q);
    else if (stages && h < h0) stages->ground.push_back(q);
  }
  if (traced_) addDropEdges();
  counts_.obstacles = band.size();
  near_band_.clear();
  for (const auto& q : padding_.points) {
    const float h = ground_.heightAbove(q.x, q.y, q.z);
    if (h >= h0 && h <= h1) near_band_.push_back(q);
  }

  const float voxel = static_cast<float>(params_.voxel_size);
  voxelNearest(band, voxel, false, voxels_, obstacles);
  voxelNearest(obstacles, voxel, true, voxels_, flat);
  counts_.voxels = obstacles.size();
  counts_.flat = flat.size();
  if (stages) {
    stages->cropped = cropped_;
    stages->obstacles = band;
  }
}

std::string CloudFilter::blindness(const Cloud& sensor_cloud) const {
  if (counts_.valid > 0) return "";
  char why[160];
  // Only a blind cloud pays for these counts: they name what is wrong in the log.
  const std::size_t returns = countReturns(sensor_cloud);
  const std::vector<uint8_t> in_band = validMask(sensor_cloud, params_.min_range, params_.max_range);
  const std::size_t n_band = std::count(in_band.begin(), in_band.end(), uint8_t(1));
  if (sensor_cloud.empty())
    std::snprintf(why, sizeof(why), "empty cloud (%u x %u points)", sensor_cloud.width, sensor_cloud.height);
  else if (returns == 0)
    std::snprintf(why, sizeof(why), "no finite return in %zu points (all NaN, infinite or zero)", sensor_cloud.size());
  else if (n_band == 0)
    std::snprintf(why, sizeof(why), "none of %zu finite returns within the range band [%.2f, %.2f] m", returns,
                  params_.min_range, params_.max_range);
  else
    std::snprintf(why, sizeof(why), "all %zu returns in the range band are isolated (outlier removal)", n_band);
  return why;
}

}  // namespace coverage_nav
