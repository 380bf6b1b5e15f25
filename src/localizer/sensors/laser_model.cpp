#include "coverage_nav/localizer/sensors/laser_model.hpp"

#include <cmath>

namespace coverage_nav {
namespace localizer {

void LikelihoodFieldLaserModel::setMap(const LikelihoodField* field) {
  field_ = field;
  rebuildTable();
}

double LikelihoodFieldLaserModel::beamLogLikelihood(double d) const {
  const double s = params_.sigma_hit;
  const double hit = std::exp(-0.5 * d * d / (s * s)) / (std::sqrt(2.0 * M_PI) * s);
  return std::log(params_.z_hit * hit + params_.z_rand / z_rand_range_);
}

// Scoring a beam is then one table look-up: the update loop does no exp/log at all.
void LikelihoodFieldLaserModel::rebuildTable() {
  log_p_.clear();
  if (!field_ || field_->empty()) return;
  const std::vector<float>& dist = field_->distances();
  log_p_.resize(dist.size());
  for (size_t i = 0; i < dist.size(); ++i) log_p_[i] = static_cast<float>(beamLogLikelihood(dist[i]));
  log_p_outside_ = static_cast<float>(beamLogLikelihood(field_->maxDistance()));
}

std::vector<Point2> LikelihoodFieldLaserModel::selectEndpoints(const RangeScan& scan) {
  const double rmin = params_.range_min >= 0.0 ? params_.range_min : scan.range_min;
  const double rmax = params_.range_max > 0.0 ? params_.range_max : scan.range_max;
  if (rmax > 0.0 && std::fabs(rmax - z_rand_range_) > 1e-6) {
    z_rand_range_ = rmax;
    rebuildTable();
  }
  std::vector<int> valid;
  valid.reserve(scan.ranges.size());
  for (size_t i = 0; i < scan.ranges.size(); ++i) {
    const float r = scan.ranges[i];
    // A max-range reading says "nothing there", which a likelihood field cannot score.
    if (std::isfinite(r) && r >= rmin && r < rmax) valid.push_back(static_cast<int>(i));
  }
  const size_t n = std::min<size_t>(valid.size(), std::max(params_.max_beams, 1));
  std::vector<Point2> out;
  out.reserve(n);
  for (size_t k = 0; k < n; ++k) {
    const int i = valid[k * valid.size() / n];
    const double a = scan.angle_min + i * scan.angle_increment;
    const Pose2D end = compose(scan.sensor_pose, Pose2D{scan.ranges[i] * std::cos(a),
                                                        scan.ranges[i] * std::sin(a), 0.0});
    out.push_back({end.x, end.y});
  }
  return out;
}

double LikelihoodFieldLaserModel::logLikelihood(const Pose2D& pose,
                                                const std::vector<Point2>& endpoints) const {
  if (log_p_.empty()) return 0.0;
  const GridGeometry& g = field_->geometry();
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  const double inv_res = 1.0 / g.resolution;
  double sum = 0.0;
  for (const Point2& p : endpoints) {
    const double wx = pose.x + c * p.x - s * p.y;
    const double wy = pose.y + s * p.x + c * p.y;
    const int ix = static_cast<int>(std::floor((wx - g.origin_x) * inv_res));
    const int iy = static_cast<int>(std::floor((wy - g.origin_y) * inv_res));
    sum += g.contains(ix, iy) ? log_p_[g.index(ix, iy)] : log_p_outside_;
  }
  return sum;
}

}  // namespace localizer
}  // namespace coverage_nav
