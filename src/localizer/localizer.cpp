#include "coverage_nav/localizer/localizer.hpp"

#include <algorithm>
#include <cmath>

namespace coverage_nav {
namespace localizer {

namespace {
// Share of the weight in the best cluster above which the belief counts as unimodal.
constexpr double kConvergedClusterWeight = 0.9;
}  // namespace

Localizer::Localizer(const LocalizerParams& params)
    : params_(params),
      filter_(params.filter, params.seed),
      motion_(params.odom),
      laser_(params.laser) {
  params_.resample_interval = std::max(1, params_.resample_interval);
}

void Localizer::setMap(const GridGeometry& geometry, const std::vector<int8_t>& occupancy) {
  // Build first, then swap: the laser model never points at a half-built field.
  auto field = std::make_unique<LikelihoodField>(geometry, occupancy,
                                                 params_.laser_likelihood_max_dist);
  laser_.setMap(field.get());
  field_ = std::move(field);
}

void Localizer::setPose(const Pose2D& mean, const Eigen::Matrix3d& covariance) {
  filter_.initGaussian(mean, covariance);
  spread_start_ = false;
  force_update_ = true;
  have_odom_ = false;
  has_estimate_ = false;
}

bool Localizer::globalLocalization() {
  if (!hasMap() || field_->freeCells().empty()) return false;
  filter_.initFrom([this](ParticleFilter::Rng& rng) { return randomFreePose(rng); });
  force_update_ = true;
  have_odom_ = false;
  has_estimate_ = false;
  spread_start_ = true;
  return true;
}

Pose2D Localizer::randomFreePose(ParticleFilter::Rng& rng) const {
  const std::vector<int>& cells = field_->freeCells();
  const GridGeometry& g = field_->geometry();
  const int cell = cells[std::uniform_int_distribution<size_t>(0, cells.size() - 1)(rng)];
  std::uniform_real_distribution<double> u(0.0, 1.0);
  return Pose2D{g.origin_x + (cell % g.width + u(rng)) * g.resolution,
                g.origin_y + (cell / g.width + u(rng)) * g.resolution,
                normalizeAngle(2.0 * M_PI * u(rng))};
}

bool Localizer::movedEnough(const OdomDelta& d) const {
  return std::fabs(d.trans) >= params_.update_min_d ||
         std::fabs(normalizeAngle(d.rot1 + d.rot2)) >= params_.update_min_a;
}

void Localizer::moveParticles(const OdomDelta& delta) {
  const OdomDelta stddev = motion_.noiseStddev(delta);
  filter_.move([&](const Pose2D& p, ParticleFilter::Rng& rng) {
    return motion_.sample(p, delta, stddev, rng);
  });
}

bool Localizer::weighParticles(const std::vector<Point2>& endpoints) {
  if (endpoints.empty()) return false;
  const std::vector<Particle>& particles = filter_.particles();
  log_lik_.resize(particles.size());
  for (size_t i = 0; i < particles.size(); ++i)
    log_lik_[i] = laser_.logLikelihood(particles[i].pose, endpoints);
  filter_.weigh(log_lik_, static_cast<double>(endpoints.size()));
  return true;
}

void Localizer::resampleParticles(const std::vector<Point2>& endpoints) {
  // At most p_random * max_particles particles are injected; the pool holds
  // recovery_candidates scored candidates for each of them, but no more than twice
  // max_particles (scoring the pool then costs at most two more full-size updates), and
  // its weights keep one in recovery_candidates of it effective (selective, yet spread).
  double p_random = filter_.recoveryProbability();
  // The short-term average forgets a bad stretch only over ~1/alpha_fast updates. Once the
  // cluster the filter reports fits the scan as well as the belief did in the long run,
  // recovery has found the pose: more particles drawn where the scan fits would only
  // plant rivals in the mirror places of a near-symmetric map.
  if (p_random > 0.0 && filter_.heaviestClusterFit(log_lik_, endpoints.size()) >=
                            filter_.longTermLikelihood())
    p_random = 0.0;
  const int max_n = filter_.params().max_particles;
  const double expected = p_random * max_n;
  const int k = std::max(1, params_.recovery_candidates);
  const int candidates = expected > 0.0 && params_.recovery_candidates > 0
                             ? std::min<int>(2 * max_n, std::ceil(expected * k))
                             : 0;
  injection_.build(
      candidates, static_cast<double>(candidates) / k,
      [this](ParticleFilter::Rng& rng) { return randomFreePose(rng); },
      [&](const Pose2D& p) { return laser_.logLikelihood(p, endpoints); },
      filter_.rng());
  if (injection_.empty())
    filter_.resample([this](ParticleFilter::Rng& rng) { return randomFreePose(rng); }, p_random);
  else
    filter_.resample([this](ParticleFilter::Rng& rng) { return injection_.draw(rng); }, p_random);
}

bool Localizer::processScan(const Pose2D& odom, const RangeScan& scan) {
  if (!initialized() || !hasMap() || !odom.isFinite()) return false;
  if (!have_odom_) {  // first scan after (re)initialisation: nothing to move yet
    odom_last_ = odom;
    have_odom_ = true;
  }
  const OdomDelta delta = OdomMotionModel::decompose(odom_last_, odom);
  if (!force_update_ && !movedEnough(delta)) return false;
  moveParticles(delta);
  odom_last_ = odom;
  // Without usable beams the belief is carried by the motion alone.
  const std::vector<Point2> endpoints = laser_.selectEndpoints(scan);
  if (weighParticles(endpoints) && ++updates_ % params_.resample_interval == 0)
    resampleParticles(endpoints);
  const PoseEstimate e = filter_.estimate();
  force_update_ = false;
  if (!e.mean.isFinite() || !e.covariance.allFinite()) return false;  // never report NaN
  // Recovery compares the recent fit with the long-term one; after a uniform start the
  // long-term average would hold the poor fit of the spread and never trigger, even if
  // the belief settled on a wrong mode of a near-symmetric map. Restart it on convergence.
  if (spread_start_ && e.weight > kConvergedClusterWeight) {
    filter_.resetRecoveryAverages();
    spread_start_ = false;
  }
  estimate_ = e;
  odom_at_estimate_ = odom;
  has_estimate_ = true;
  return true;
}

}  // namespace localizer
}  // namespace coverage_nav
