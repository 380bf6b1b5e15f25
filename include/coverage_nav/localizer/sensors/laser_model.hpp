// Likelihood-field laser model (Probabilistic Robotics, §6.4): each beam end point is
// scored by its distance to the nearest obstacle, as a mixture of a Gaussian hit and a
// uniform random reading. Beams are treated as independent (their log-likelihoods add).
#pragma once

#include <vector>

#include "coverage_nav/localizer/map/likelihood_field.hpp"
#include "coverage_nav/localizer/pose2d.hpp"

namespace coverage_nav {
namespace localizer {

struct LaserModelParams {
  double z_hit = 0.80;      ///< weight of the Gaussian hit (laser_z_hit)
  double z_rand = 0.20;     ///< weight of uniform random readings (laser_z_rand)
  double sigma_hit = 0.1;   ///< m, stddev of the hit (laser_sigma_hit)
  int max_beams = 60;       ///< beams used per update (laser_max_beams)
  double range_min = -1.0;  ///< m, shorter readings are dropped; < 0: the scan's own
  double range_max = -1.0;  ///< m, longer readings are dropped; < 0: the scan's own
};

/// One planar scan as sensor_msgs/LaserScan carries it, plus where the sensor sits.
struct RangeScan {
  std::vector<float> ranges;    ///< m; NaN, inf or out-of-range entries are skipped
  double angle_min = 0.0;       ///< rad
  double angle_increment = 0.0; ///< rad
  double range_min = 0.0;       ///< m
  double range_max = 0.0;       ///< m
  Pose2D sensor_pose;           ///< sensor frame in base_link
};

struct Point2 {
  double x = 0.0;
  double y = 0.0;
};

class LikelihoodFieldLaserModel {
 public:
  explicit LikelihoodFieldLaserModel(const LaserModelParams& params = {}) : params_(params) {}

  const LaserModelParams& params() const { return params_; }

  /// Uses `field` (kept by pointer: it must outlive the model or be replaced first).
  void setMap(const LikelihoodField* field);

  /// End points in base_link of at most max_beams valid beams, spread evenly over the scan.
  /// Also fixes the range_max the random-reading density uses.
  std::vector<Point2> selectEndpoints(const RangeScan& scan);

  /// Sum over end points of log p(beam | base at `pose`).
  double logLikelihood(const Pose2D& pose, const std::vector<Point2>& endpoints) const;

  /// log p of one beam ending at distance `d` (m) from the nearest obstacle.
  double beamLogLikelihood(double d) const;

 private:
  void rebuildTable();

  LaserModelParams params_;
  const LikelihoodField* field_ = nullptr;
  double z_rand_range_ = 35.0;     // m, range over which random readings spread
  std::vector<float> log_p_;       // per cell: log p of a beam ending there
  float log_p_outside_ = 0.0f;     // a beam ending outside the map (no obstacle near)
};

}  // namespace localizer
}  // namespace coverage_nav
