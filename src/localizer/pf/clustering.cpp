// Clusters and moments of a particle set: the filter reports the heaviest cluster, so a
// multi-modal belief (global localization, kidnapping) does not average distant modes.
#include <cmath>
#include <unordered_map>

#include "coverage_nav/localizer/pf/particle_filter.hpp"

namespace coverage_nav {
namespace localizer {

PoseEstimate weightedMean(const std::vector<const Particle*>& particles) {
  PoseEstimate e;
  double sx = 0.0, sy = 0.0, sc = 0.0, ss = 0.0;
  for (const Particle* p : particles) {
    e.weight += p->weight;
    sx += p->weight * p->pose.x;
    sy += p->weight * p->pose.y;
    sc += p->weight * std::cos(p->pose.yaw);
    ss += p->weight * std::sin(p->pose.yaw);
  }
  if (!(e.weight > 0.0)) return PoseEstimate{};
  e.mean = Pose2D{sx / e.weight, sy / e.weight, std::atan2(ss, sc)};
  for (const Particle* p : particles) {
    const Eigen::Vector3d d(p->pose.x - e.mean.x, p->pose.y - e.mean.y,
                            angleDiff(p->pose.yaw, e.mean.yaw));
    e.covariance += (p->weight / e.weight) * d * d.transpose();
  }
  return e;
}

std::vector<std::vector<int>> clusterParticles(const std::vector<Particle>& particles,
                                               const PoseBinning& binning) {
  std::unordered_map<int64_t, std::vector<int>> members;
  for (size_t i = 0; i < particles.size(); ++i)
    members[binning.key(particles[i].pose)].push_back(static_cast<int>(i));
  const int yaw_bins = binning.yawBins();
  std::unordered_map<int64_t, bool> visited;
  std::vector<std::vector<int>> clusters;
  for (const auto& seed : members) {
    if (visited[seed.first]) continue;
    visited[seed.first] = true;
    std::vector<int> cluster;
    std::vector<int64_t> stack{seed.first};
    while (!stack.empty()) {  // flood fill over occupied neighbour bins
      const int64_t key = stack.back();
      stack.pop_back();
      const std::vector<int>& here = members[key];
      cluster.insert(cluster.end(), here.begin(), here.end());
      int64_t ix, iy, it;
      PoseBinning::unpack(key, ix, iy, it);
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dt = -1; dt <= 1; ++dt) {
            const int64_t next = PoseBinning::pack(ix + dx, iy + dy, (it + dt + yaw_bins) % yaw_bins);
            if (members.count(next) && !visited[next]) {
              visited[next] = true;
              stack.push_back(next);
            }
          }
    }
    clusters.push_back(std::move(cluster));
  }
  return clusters;
}

}  // namespace localizer
}  // namespace coverage_nav
