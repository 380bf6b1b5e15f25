// The AMCL-like localizer without ROS: map, particle filter, odometry motion model and
// likelihood-field laser model, with update gating. The ROS node and the benchmark both
// drive this class; it owns no threads and no clocks.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "coverage_nav/localizer/map/likelihood_field.hpp"
#include "coverage_nav/localizer/pf/injection.hpp"
#include "coverage_nav/localizer/pf/particle_filter.hpp"
#include "coverage_nav/localizer/sensors/laser_model.hpp"
#include "coverage_nav/localizer/sensors/odom_motion_model.hpp"

namespace coverage_nav {
namespace localizer {

struct LocalizerParams {
  ParticleFilterParams filter;
  OdomModelParams odom;
  LaserModelParams laser;
  double laser_likelihood_max_dist = 2.0;  ///< m, distance map clipped here
  double update_min_d = 0.1;               ///< m of odometry travel between filter updates
  double update_min_a = 0.1;               ///< rad of odometry rotation between filter updates
  int resample_interval = 1;               ///< filter updates per resampling
  /// Uniform free-space candidates scored against the scan per injected recovery particle
  /// (recovery_candidates; see pf/injection.hpp). 0: uniform injection, as amcl.
  int recovery_candidates = 10;
  uint64_t seed = 0;                       ///< random seed (runs are reproducible)
};

class Localizer {
 public:
  explicit Localizer(const LocalizerParams& params = {});

  const LocalizerParams& params() const { return params_; }

  /// Replaces the map (ROS occupancy values). Particles are kept.
  void setMap(const GridGeometry& geometry, const std::vector<int8_t>& occupancy);
  bool hasMap() const { return field_ && !field_->empty(); }
  const LikelihoodField* map() const { return field_.get(); }

  /// Starts from N(mean, covariance); the next scan updates the filter at once.
  void setPose(const Pose2D& mean, const Eigen::Matrix3d& covariance);
  /// Spreads the particles uniformly over the free space; false without a map.
  bool globalLocalization();
  bool initialized() const { return !filter_.particles().empty(); }

  /// Feeds one scan together with the odometry pose (odom → base_link) at its stamp.
  /// Runs the filter when the odometry moved by update_min_d / update_min_a since the
  /// last update (or after (re)initialisation). Returns true when it ran.
  bool processScan(const Pose2D& odom, const RangeScan& scan);

  /// The belief at the last update.
  const PoseEstimate& estimate() const { return estimate_; }
  /// map → odom implied by the estimate and the odometry at the last update.
  Pose2D mapToOdom() const { return compose(estimate_.mean, inverse(odom_at_estimate_)); }
  /// False until the first update after (re)initialisation has produced an estimate.
  bool hasEstimate() const { return has_estimate_; }

  const ParticleFilter& filter() const { return filter_; }
  /// Candidates of the last recovery injection (empty when none was injected).
  const InjectionPool& injectionPool() const { return injection_; }
  /// Uniformly random pose in a free cell (what global localization and recovery draw).
  Pose2D randomFreePose(ParticleFilter::Rng& rng) const;

 private:
  bool movedEnough(const OdomDelta& delta) const;
  void moveParticles(const OdomDelta& delta);
  bool weighParticles(const std::vector<Point2>& endpoints);
  void resampleParticles(const std::vector<Point2>& endpoints);

  LocalizerParams params_;
  ParticleFilter filter_;
  OdomMotionModel motion_;
  LikelihoodFieldLaserModel laser_;
  std::unique_ptr<LikelihoodField> field_;
  InjectionPool injection_;     // where this update's recovery particles come from
  std::vector<double> log_lik_; // the last update's log-likelihood per particle
  PoseEstimate estimate_;
  Pose2D odom_at_estimate_;
  Pose2D odom_last_;            // odometry at the last filter update
  bool have_odom_ = false;
  bool force_update_ = false;
  bool has_estimate_ = false;
  bool spread_start_ = false;   // averages began on a uniform spread (see processScan)
  int updates_ = 0;
};

}  // namespace localizer
}  // namespace coverage_nav
