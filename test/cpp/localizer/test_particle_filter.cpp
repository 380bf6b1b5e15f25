// Particle filter mechanics: KLD bounds, resampling, recovery averages and clustering.
#include <gtest/gtest.h>

#include <cmath>

#include "coverage_nav/localizer/pf/particle_filter.hpp"

using namespace coverage_nav::localizer;

namespace {

ParticleFilterParams smallFilter() {
  ParticleFilterParams p;
  p.min_particles = 100;
  p.max_particles = 3000;
  return p;
}

ParticleFilter::PoseSampler uniformIn(double size) {
  return [size](ParticleFilter::Rng& rng) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    return Pose2D{size * u(rng), size * u(rng), normalizeAngle(2 * M_PI * u(rng))};
  };
}

}  // namespace

TEST(Kld, BoundGrowsWithOccupiedBinsAndShrinksWithError) {
  EXPECT_EQ(kldSampleBound(1, 0.01, 0.99), 1);
  // k = 2: (1 / 0.02) * (1 - 2/9 + sqrt(2/9) * 0.99)^3
  const double x = 1 - 2.0 / 9 + std::sqrt(2.0 / 9) * 0.99;
  EXPECT_EQ(kldSampleBound(2, 0.01, 0.99), static_cast<int>(std::ceil(50 * x * x * x)));
  EXPECT_LT(kldSampleBound(10, 0.01, 0.99), kldSampleBound(100, 0.01, 0.99));
  EXPECT_GT(kldSampleBound(10, 0.01, 0.99), kldSampleBound(10, 0.05, 0.99));
}

TEST(Kld, BinningWrapsYawAndSeparatesNeighbours) {
  PoseBinning b;
  EXPECT_EQ(b.yawBins(), 36);
  EXPECT_EQ(b.key(Pose2D{0.1, 0.1, M_PI}), b.key(Pose2D{0.1, 0.1, -M_PI}));
  EXPECT_EQ(b.key(Pose2D{0.1, 0.1, 2 * M_PI + 0.2}), b.key(Pose2D{0.1, 0.1, 0.2}));
  EXPECT_NE(b.key(Pose2D{0.1, 0.1, 0.0}), b.key(Pose2D{0.6, 0.1, 0.0}));
  int64_t ix, iy, it;
  PoseBinning::unpack(b.key(Pose2D{-1.2, 3.4, 0.0}), ix, iy, it);
  EXPECT_EQ(ix, -3);
  EXPECT_EQ(iy, 6);
  EXPECT_EQ(it, 18);
}

TEST(ParticleFilter, ConcentratedBeliefShrinksToMinParticles) {
  ParticleFilter pf(smallFilter(), 1);
  // Well inside one x-y-yaw bin.
  pf.initGaussian(Pose2D{1.2, 1.2, 0.1}, Eigen::Vector3d(1e-4, 1e-4, 1e-4).asDiagonal());
  ASSERT_EQ(pf.particles().size(), 3000u);
  pf.resample(uniformIn(10));
  EXPECT_EQ(pf.particles().size(), 100u);
}

TEST(ParticleFilter, SpreadBeliefKeepsManyParticlesWithinBounds) {
  ParticleFilter pf(smallFilter(), 2);
  pf.initFrom(uniformIn(20));
  pf.resample(uniformIn(20));
  // 20 m x 20 m x 36 yaw bins: far more bins than particles, so the bound is never met.
  EXPECT_EQ(pf.particles().size(), 3000u);
  ParticleFilter mid(smallFilter(), 2);
  mid.initGaussian(Pose2D{5, 5, 0}, Eigen::Vector3d(0.01, 0.01, 0.003).asDiagonal());
  mid.resample(uniformIn(20));
  EXPECT_GT(mid.particles().size(), 100u);
  EXPECT_LT(mid.particles().size(), 3000u);
}

TEST(ParticleFilter, LowVarianceResamplingFollowsTheWeights) {
  ParticleFilterParams params = smallFilter();
  params.min_particles = 3000;  // keep the whole comb
  ParticleFilter pf(params, 3);
  // Three contiguous runs of 1000 particles at x = 0, 10, 20: systematic resampling
  // keeps each run's share within one particle of its weight.
  int drawn = 0;
  pf.initFrom([&drawn](ParticleFilter::Rng&) { return Pose2D{double(drawn++ / 1000) * 10, 0, 0}; });
  // Per-particle likelihood 1 : 2 : 7 by run.
  std::vector<double> ll;
  for (const Particle& p : pf.particles()) ll.push_back(std::log(p.pose.x == 0 ? 1 : p.pose.x == 10 ? 2 : 7));
  std::vector<double> mass(3, 0.0);
  pf.weigh(ll, 1.0);
  for (const Particle& p : pf.particles()) mass[int(p.pose.x / 10)] += p.weight;
  pf.resample(uniformIn(1));
  std::vector<double> count(3, 0.0);
  for (const Particle& p : pf.particles()) count[int(p.pose.x / 10)] += 1.0 / pf.particles().size();
  // Systematic resampling: each share is within one particle of the weight.
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(count[k], mass[k], 1.0 / 3000 + 1e-12);
}

TEST(ParticleFilter, RecoveryProbabilityRisesWhenLikelihoodDrops) {
  ParticleFilter pf(smallFilter(), 4);
  pf.initGaussian(Pose2D{1, 1, 0}, Eigen::Matrix3d::Identity() * 0.01);
  const size_t n = pf.particles().size();
  for (int i = 0; i < 50; ++i) pf.weigh(std::vector<double>(n, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(pf.recoveryProbability(), 0.0);
  for (int i = 0; i < 10; ++i) pf.weigh(std::vector<double>(n, std::log(0.05)), 1.0);
  EXPECT_GT(pf.recoveryProbability(), 0.5);
  // Injected particles come from the sampler: far from the tracked pose.
  pf.resample([](ParticleFilter::Rng&) { return Pose2D{50, 50, 0}; });
  int far = 0;
  for (const Particle& p : pf.particles()) far += p.pose.x == 50;
  EXPECT_GT(far, 0.4 * pf.particles().size());
}

TEST(ParticleFilter, RecoveryAveragesStartAsRunningMeansAfterAReset) {
  // A belief that has just converged fits poorly at first (e^-3 per beam), then well (1).
  // The long-term average must rise to the good fit within tens of updates, not the
  // ~1/alpha_slow = 1000 an exponential average started on the poor value would take,
  // or a later drop (a kidnap) could not trigger recovery.
  ParticleFilter pf(smallFilter(), 6);
  pf.initGaussian(Pose2D{1, 1, 0}, Eigen::Matrix3d::Identity() * 0.01);
  const size_t n = pf.particles().size();
  pf.resetRecoveryAverages();
  pf.weigh(std::vector<double>(n, -3.0), 1.0);
  for (int i = 0; i < 40; ++i) pf.weigh(std::vector<double>(n, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(pf.recoveryProbability(), 0.0);
  // The fit falls to half of what it was: within 5 updates, recovery asks for particles.
  for (int i = 0; i < 5; ++i) pf.weigh(std::vector<double>(n, std::log(0.5)), 1.0);
  EXPECT_GT(pf.recoveryProbability(), 0.1);
}

TEST(ParticleFilter, EstimateIsTheHeaviestClusterNotTheAverage) {
  ParticleFilter pf(smallFilter(), 5);
  pf.initFrom([](ParticleFilter::Rng& rng) {
    std::normal_distribution<double> n(0.0, 0.05);
    const bool a = std::uniform_int_distribution<int>(0, 1)(rng);
    return a ? Pose2D{2 + n(rng), 2 + n(rng), 3.1} : Pose2D{8 + n(rng), 8 + n(rng), 0.0};
  });
  std::vector<double> ll;
  for (const Particle& p : pf.particles()) ll.push_back(p.pose.x < 5 ? 0.0 : std::log(0.5));
  pf.weigh(ll, 1.0);
  const PoseEstimate e = pf.estimate();
  EXPECT_NEAR(e.mean.x, 2.0, 0.02);
  EXPECT_NEAR(e.mean.y, 2.0, 0.02);
  EXPECT_NEAR(std::fabs(e.mean.yaw), 3.1, 1e-6);  // circular mean across ±pi is fine
  EXPECT_NEAR(e.weight, 2.0 / 3.0, 0.05);
  EXPECT_NEAR(e.covariance(0, 0), 0.05 * 0.05, 0.001);
  EXPECT_TRUE(e.covariance.allFinite());
}

TEST(ParticleFilter, HeaviestClusterFitIsTheFitOfTheReportedCluster) {
  // Two clusters: the one at (2, 2) fits e^-1 per beam and gets 2/3 of the weight (with
  // 10 beams); the other fits e^-1.1. The fit reported is the heavy one's, not the mean.
  ParticleFilter pf(smallFilter(), 8);
  pf.initFrom([](ParticleFilter::Rng& rng) {
    std::normal_distribution<double> n(0.0, 0.05);
    const bool a = std::uniform_int_distribution<int>(0, 1)(rng);
    return a ? Pose2D{2 + n(rng), 2 + n(rng), 0.0} : Pose2D{8 + n(rng), 8 + n(rng), 0.0};
  });
  std::vector<double> ll;
  for (const Particle& p : pf.particles()) ll.push_back(p.pose.x < 5 ? -10.0 : -11.0);
  pf.weigh(ll, 10.0);
  EXPECT_NEAR(pf.heaviestClusterFit(ll, 10.0), std::exp(-1.0), 1e-9);
  EXPECT_GT(pf.estimate().weight, 0.6);
  EXPECT_DOUBLE_EQ(pf.heaviestClusterFit(std::vector<double>(3, 0.0), 10.0), 0.0);  // mismatch
}

TEST(ParticleFilter, ClusteringJoinsAcrossTheYawWrap) {
  std::vector<Particle> ps = {{Pose2D{0.1, 0.1, M_PI - 0.01}, 0.5}, {Pose2D{0.1, 0.1, -M_PI + 0.01}, 0.5}};
  EXPECT_EQ(clusterParticles(ps, PoseBinning{}).size(), 1u);
  ps.push_back({Pose2D{5, 5, 0}, 0.0});
  EXPECT_EQ(clusterParticles(ps, PoseBinning{}).size(), 2u);
}
