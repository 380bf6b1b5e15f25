// Particle filter over planar poses: importance weights in log space, low-variance
// resampling with a KLD-sampling adaptive count, and random particles injected when the
// short-term average likelihood falls below the long-term one (Augmented MCL,
// Probabilistic Robotics §8.3.5). Models are supplied by the caller. ROS-free.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <random>
#include <vector>

#include "coverage_nav/localizer/pf/kld.hpp"
#include "coverage_nav/localizer/pose2d.hpp"

namespace coverage_nav {
namespace localizer {

struct Particle {
  Pose2D pose;
  double weight = 0.0;  ///< normalised: the weights of a filter sum to 1
};

struct ParticleFilterParams {
  int min_particles = 500;    ///< lower bound of the adaptive count
  int max_particles = 5000;   ///< upper bound, and the size after (re)initialisation
  double kld_err = 0.01;      ///< allowed KL divergence of the sample set
  double kld_z = 0.99;        ///< upper standard-normal quantile of the bound
  double alpha_slow = 0.001;  ///< rate of the long-term likelihood average (recovery_alpha_slow)
  double alpha_fast = 0.1;    ///< rate of the short-term likelihood average (recovery_alpha_fast)
  /// Beams are not independent, so a raw product of 60 beam likelihoods is overconfident
  /// and kills every hypothesis but one while the belief is still wide (global
  /// localization, kidnapping). Each update's likelihood is raised to the largest power
  /// <= 1 that keeps at least this fraction of the particles effective (adaptive
  /// tempering); a converged belief is not affected. 0 turns it off.
  double min_effective_fraction = 0.05;
  PoseBinning binning;        ///< histogram for KLD-sampling and clustering
};

/// The filter's pose belief: the best cluster's weighted mean and covariance.
struct PoseEstimate {
  Pose2D mean;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  ///< x, y, yaw (m², rad²)
  double weight = 0.0;  ///< share of the total weight in the chosen cluster
};

class ParticleFilter {
 public:
  using Rng = std::mt19937_64;
  using PoseSampler = std::function<Pose2D(Rng&)>;

  explicit ParticleFilter(const ParticleFilterParams& params = {}, uint64_t seed = 0);

  const ParticleFilterParams& params() const { return params_; }
  const std::vector<Particle>& particles() const { return particles_; }
  Rng& rng() { return rng_; }

  /// max_particles particles drawn from N(mean, covariance) (x, y, yaw).
  void initGaussian(const Pose2D& mean, const Eigen::Matrix3d& covariance);
  /// max_particles particles drawn from `sampler` (e.g. uniform over free space).
  void initFrom(const PoseSampler& sampler);

  /// Moves each particle: pose = motion(pose, rng).
  template <class Motion>
  void move(Motion&& motion) {
    for (Particle& p : particles_) p.pose = motion(p.pose, rng_);
  }

  /// Multiplies the weights by exp(log_likelihood[i]) and renormalises.
  /// @param per_beam_scale divides each log-likelihood before it feeds the recovery
  ///   averages (the beam count: a geometric mean per beam does not swing with it).
  void weigh(const std::vector<double>& log_likelihood, double per_beam_scale);

  /// Draws a new set: low-variance resampling, KLD-sized, with random particles from
  /// `random_pose` in the proportion recoveryProbability().
  void resample(const PoseSampler& random_pose) { resample(random_pose, recoveryProbability()); }
  /// The same with the share of random particles given.
  void resample(const PoseSampler& random_pose, double p_random);

  /// The tempering exponent the last weigh() used (1: the full likelihood).
  double lastTemperature() const { return last_temperature_; }

  /// max(0, 1 - w_fast / w_slow): the share of random particles the next resample injects.
  double recoveryProbability() const;

  /// The long-term average likelihood per beam (w_slow; 0 before the first update).
  double longTermLikelihood() const { return w_slow_; }

  /// Weighted mean of exp(log_likelihood[i] / per_beam_scale) (the per-beam fit) over the
  /// heaviest cluster of the current weights: how well the belief the filter reports fits.
  double heaviestClusterFit(const std::vector<double>& log_likelihood, double per_beam_scale) const;

  /// Restarts the recovery averages from the next update's likelihood.
  void resetRecoveryAverages() {
    w_slow_ = w_fast_ = 0.0;
    averaged_ = 0;
  }

  /// Effective sample size 1 / sum(w²).
  double effectiveSampleSize() const;

  /// Mean and covariance of the heaviest cluster of occupied histogram bins.
  PoseEstimate estimate() const;

 private:
  ParticleFilterParams params_;
  Rng rng_;
  std::vector<Particle> particles_;
  double w_slow_ = 0.0;
  double w_fast_ = 0.0;
  long averaged_ = 0;  // updates the averages have seen since their reset
  double last_temperature_ = 1.0;
};

/// Largest exponent b in [0, 1] such that weights w_i * exp(b * ll_i) keep an effective
/// sample size of at least `min_ess` (bisection; the ESS falls as b grows).
double temperForEss(const std::vector<double>& log_weight, const std::vector<double>& ll,
                    double min_ess);

/// Weighted mean (circular in yaw) and covariance of a set of particles.
PoseEstimate weightedMean(const std::vector<const Particle*>& particles);

/// Particle indices grouped by connected occupied bins (26-neighbourhood, yaw wraps).
std::vector<std::vector<int>> clusterParticles(const std::vector<Particle>& particles,
                                               const PoseBinning& binning);

}  // namespace localizer
}  // namespace coverage_nav
