#include "coverage_nav/localizer/pf/particle_filter.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <utility>

namespace coverage_nav {
namespace localizer {

ParticleFilter::ParticleFilter(const ParticleFilterParams& params, uint64_t seed)
    : params_(params), rng_(seed) {
  params_.min_particles = std::max(1, params_.min_particles);
  params_.max_particles = std::max(params_.min_particles, params_.max_particles);
}

void ParticleFilter::initGaussian(const Pose2D& mean, const Eigen::Matrix3d& covariance) {
  // A square root that tolerates a semi-definite covariance (e.g. zero yaw variance).
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(covariance);
  const Eigen::Matrix3d root = eig.eigenvectors() *
                               eig.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
  std::normal_distribution<double> n01(0.0, 1.0);
  initFrom([&](Rng& rng) {
    const Eigen::Vector3d e = root * Eigen::Vector3d(n01(rng), n01(rng), n01(rng));
    return Pose2D{mean.x + e.x(), mean.y + e.y(), normalizeAngle(mean.yaw + e.z())};
  });
}

void ParticleFilter::initFrom(const PoseSampler& sampler) {
  const int n = params_.max_particles;
  particles_.assign(n, Particle{});
  for (Particle& p : particles_) p = Particle{sampler(rng_), 1.0 / n};
  // A new belief starts its likelihood history afresh.
  resetRecoveryAverages();
}

namespace {

// ESS of the weights exp(lw_i + b * ll_i), computed with a shift for range.
double essAt(const std::vector<double>& lw, const std::vector<double>& ll, double b) {
  double best = -INFINITY;
  for (size_t i = 0; i < lw.size(); ++i) best = std::max(best, lw[i] + b * ll[i]);
  double sum = 0.0, sq = 0.0;
  for (size_t i = 0; i < lw.size(); ++i) {
    const double w = std::exp(lw[i] + b * ll[i] - best);
    sum += w;
    sq += w * w;
  }
  return sq > 0.0 ? sum * sum / sq : 0.0;
}

}  // namespace

double temperForEss(const std::vector<double>& lw, const std::vector<double>& ll,
                    double min_ess) {
  if (essAt(lw, ll, 1.0) >= min_ess) return 1.0;
  double lo = 0.0, hi = 1.0;
  for (int it = 0; it < 30; ++it) {
    const double mid = 0.5 * (lo + hi);
    (essAt(lw, ll, mid) >= min_ess ? lo : hi) = mid;
  }
  return lo;
}

void ParticleFilter::weigh(const std::vector<double>& log_likelihood, double per_beam_scale) {
  if (log_likelihood.size() != particles_.size() || particles_.empty()) return;
  const double scale = per_beam_scale > 0.0 ? per_beam_scale : 1.0;
  double avg = 0.0;
  std::vector<double> lw(particles_.size());
  for (size_t i = 0; i < particles_.size(); ++i) {
    const Particle& p = particles_[i];
    avg += p.weight * std::exp(log_likelihood[i] / scale);
    lw[i] = p.weight > 0.0 ? std::log(p.weight) : -INFINITY;
  }
  const double min_ess = params_.min_effective_fraction * particles_.size();
  last_temperature_ = min_ess > 0.0 ? temperForEss(lw, log_likelihood, min_ess) : 1.0;
  double best = -INFINITY;
  for (size_t i = 0; i < lw.size(); ++i) {
    lw[i] += last_temperature_ * log_likelihood[i];
    best = std::max(best, lw[i]);
  }
  if (!std::isfinite(best)) return;  // nothing usable: keep the prior weights
  double total = 0.0;
  // Shifting by the best log-weight keeps exp() in range for any number of beams.
  for (size_t i = 0; i < lw.size(); ++i) total += (particles_[i].weight = std::exp(lw[i] - best));
  for (Particle& p : particles_) p.weight /= total;
  // Running means until the averages are older than their time constants (a bias-
  // corrected start): a long-term average that began on one poor fit (a belief that had
  // just converged, still misaligned) would otherwise stay below the tracking fit for
  // ~1/alpha_slow updates, and recovery could not trigger in that time.
  const double n = ++averaged_;
  w_slow_ += std::max(params_.alpha_slow, 1.0 / n) * (avg - w_slow_);
  w_fast_ += std::max(params_.alpha_fast, 1.0 / n) * (avg - w_fast_);
}

double ParticleFilter::recoveryProbability() const {
  if (w_slow_ <= 0.0) return 0.0;
  return std::max(0.0, 1.0 - w_fast_ / w_slow_);
}

double ParticleFilter::effectiveSampleSize() const {
  double sq = 0.0;
  for (const Particle& p : particles_) sq += p.weight * p.weight;
  return sq > 0.0 ? 1.0 / sq : 0.0;
}

double ParticleFilter::heaviestClusterFit(const std::vector<double>& log_likelihood,
                                          double per_beam_scale) const {
  if (log_likelihood.size() != particles_.size()) return 0.0;
  const double scale = per_beam_scale > 0.0 ? per_beam_scale : 1.0;
  double best_weight = 0.0, best_fit = 0.0;
  for (const std::vector<int>& cluster : clusterParticles(particles_, params_.binning)) {
    double w = 0.0, fit = 0.0;
    for (int i : cluster) {
      w += particles_[i].weight;
      fit += particles_[i].weight * std::exp(log_likelihood[i] / scale);
    }
    if (w > best_weight) {
      best_weight = w;
      best_fit = fit / w;
    }
  }
  return best_fit;
}

void ParticleFilter::resample(const PoseSampler& random_pose, double p_random) {
  if (particles_.empty()) return;
  const int m = params_.max_particles;
  // 1. Low-variance (systematic) resampling to max_particles: one random offset, then
  //    a comb of equally spaced pointers into the cumulative weights.
  std::vector<Pose2D> comb(m);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double step = 1.0 / m;
  double target = u01(rng_) * step, cumulative = particles_[0].weight;
  size_t i = 0;
  for (int j = 0; j < m; ++j, target += step) {
    while (target > cumulative && i + 1 < particles_.size()) cumulative += particles_[++i].weight;
    comb[j] = particles_[i].pose;
  }
  // 2. KLD-sampling keeps a uniformly random prefix of that set (a partial shuffle), so the
  //    kept samples follow the weights however many of them the bound asks for.
  BinCounter bins(params_.binning);
  std::vector<Particle> next;
  next.reserve(m);
  for (int j = 0; j < m; ++j) {
    std::swap(comb[j], comb[std::uniform_int_distribution<int>(j, m - 1)(rng_)]);
    Pose2D pose = comb[j];
    if (p_random > 0.0 && u01(rng_) < p_random) pose = random_pose(rng_);
    next.push_back(Particle{pose, 0.0});
    bins.add(pose);
    const int n = static_cast<int>(next.size());
    if (n >= params_.min_particles &&
        n >= kldSampleBound(bins.count(), params_.kld_err, params_.kld_z))
      break;
  }
  for (Particle& p : next) p.weight = 1.0 / next.size();
  particles_ = std::move(next);
}

PoseEstimate ParticleFilter::estimate() const {
  PoseEstimate best;
  for (const std::vector<int>& cluster : clusterParticles(particles_, params_.binning)) {
    std::vector<const Particle*> members;
    members.reserve(cluster.size());
    for (int idx : cluster) members.push_back(&particles_[idx]);
    PoseEstimate e = weightedMean(members);
    if (e.weight > best.weight) best = e;
  }
  return best;
}

}  // namespace localizer
}  // namespace coverage_nav
