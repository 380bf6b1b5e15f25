// Where recovery puts its random particles. amcl (Augmented MCL, Probabilistic Robotics
// §8.3.5) draws them uniformly over the free space; in a 20 x 16 m map a 5000-particle
// injection then lands about one particle per update in the basin (±0.3 m, ±5°) of the
// true pose, so recovery takes many updates, and none where the drive is short. Here the
// injected particles are drawn from a sensor-driven proposal instead, as Mixture-MCL's dual
// samples (Thrun, Fox, Burgard, Dellaert, "Robust Monte Carlo localization for mobile
// robots", AIJ 2001): `factor` uniform candidates per injected particle are scored against
// the current scan, and the injected particles are drawn from them in proportion to the
// tempered scores. ROS-free.
#pragma once

#include <functional>
#include <random>
#include <vector>

#include "coverage_nav/localizer/pose2d.hpp"

namespace coverage_nav {
namespace localizer {

class InjectionPool {
 public:
  using Rng = std::mt19937_64;
  using PoseSampler = std::function<Pose2D(Rng&)>;
  using PoseScore = std::function<double(const Pose2D&)>;  ///< log-likelihood of the scan

  /// Draws `candidates` poses from `uniform`, scores them, and weights them by
  /// exp(b * score) with the largest b <= 1 that keeps an effective size of at least
  /// `min_ess` (so the draws stay spread over every well-fitting basin instead of
  /// piling on the single best candidate).
  void build(int candidates, double min_ess, const PoseSampler& uniform, const PoseScore& score,
             Rng& rng);

  bool empty() const { return poses_.empty(); }
  size_t size() const { return poses_.size(); }
  const std::vector<Pose2D>& poses() const { return poses_; }
  /// Normalised weights of poses(), same order.
  const std::vector<double>& weights() const { return weights_; }

  /// One candidate, drawn in proportion to its weight; empty(): undefined.
  Pose2D draw(Rng& rng) const;

 private:
  std::vector<Pose2D> poses_;
  std::vector<double> weights_;
  std::vector<double> cumulative_;
};

}  // namespace localizer
}  // namespace coverage_nav
