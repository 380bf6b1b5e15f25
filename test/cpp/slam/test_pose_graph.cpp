// The pose graph: analytic Jacobians, a drifted square loop closed by one loop edge, and a
// wrong loop edge that the robust kernel and the outlier check keep from bending the graph.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "coverage_nav/slam/pose_graph.hpp"

using namespace coverage_nav::slam;

namespace {

// A 10 m square driven in 1 m steps: 40 poses, a left turn at each corner.
std::vector<Pose2D> squareTruth() {
  std::vector<Pose2D> out;
  Pose2D p{0.0, 0.0, 0.0};
  for (int side = 0; side < 4; ++side)
    for (int step = 0; step < 10; ++step) {
      out.push_back(p);
      p = compose(p, Pose2D{1.0, 0.0, step == 9 ? M_PI / 2 : 0.0});
    }
  return out;
}

Matrix3 information(double sxy, double syaw) {
  return Vector3(1.0 / (sxy * sxy), 1.0 / (sxy * sxy), 1.0 / (syaw * syaw)).asDiagonal();
}

// Odometry edges with a yaw bias and noise; nodes start at the dead-reckoned poses.
PoseGraph driftedSquare(const std::vector<Pose2D>& truth, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  PoseGraph g;
  Pose2D dead = truth[0];
  g.addNode(dead);
  for (size_t i = 1; i < truth.size(); ++i) {
    Pose2D z = between(truth[i - 1], truth[i]);
    z = {z.x * 1.01 + 0.01 * n(rng), z.y + 0.01 * n(rng), z.yaw + 0.01 + 0.005 * n(rng)};
    dead = compose(dead, z);
    g.addNode(dead);
    GraphEdge e;
    e.from = static_cast<int>(i) - 1;
    e.to = static_cast<int>(i);
    e.measurement = z;
    e.information = information(0.02, 0.015);
    g.addEdge(e);
  }
  return g;
}

GraphEdge loopEdge(int from, int to, const Pose2D& z) {
  GraphEdge e;
  e.from = from;
  e.to = to;
  e.measurement = z;
  e.information = information(0.01, 0.005);
  e.kind = EdgeKind::kLoop;
  return e;
}

double maxError(const PoseGraph& g, const std::vector<Pose2D>& truth) {
  double worst = 0.0;
  for (size_t i = 0; i < truth.size(); ++i)
    worst = std::max(worst, std::hypot(g.poses()[i].x - truth[i].x, g.poses()[i].y - truth[i].y));
  return worst;
}

}  // namespace

TEST(PoseGraph, JacobiansMatchNumericalDifferentiation) {
  const Pose2D xi{1.0, -2.0, 0.7}, xj{3.5, 0.5, -2.9}, z{2.0, 1.0, 2.5};
  Matrix3 a, b;
  const Vector3 e0 = edgeResidual(xi, xj, z, &a, &b);
  const double h = 1e-6;
  for (int k = 0; k < 3; ++k) {
    Pose2D pi = xi, pj = xj;
    (k == 0 ? pi.x : k == 1 ? pi.y : pi.yaw) += h;
    (k == 0 ? pj.x : k == 1 ? pj.y : pj.yaw) += h;
    Vector3 di = edgeResidual(pi, xj, z) - e0, dj = edgeResidual(xi, pj, z) - e0;
    di(2) = normalizeAngle(di(2));
    dj(2) = normalizeAngle(dj(2));
    for (int r = 0; r < 3; ++r) {
      EXPECT_NEAR(a(r, k), di(r) / h, 1e-5);
      EXPECT_NEAR(b(r, k), dj(r) / h, 1e-5);
    }
  }
}

TEST(PoseGraph, ALoopEdgePullsADriftedSquareBackToTheTruth) {
  const std::vector<Pose2D> truth = squareTruth();
  PoseGraph g = driftedSquare(truth, 1);
  const double before = maxError(g, truth);
  ASSERT_GT(before, 1.0);  // the bias alone leaves the end metres off
  const int last = static_cast<int>(truth.size()) - 1;
  ASSERT_TRUE(g.addEdge(loopEdge(last, 0, between(truth[last], truth[0]))));
  const OptimizeReport r = g.optimize(OptimizerParams{});
  EXPECT_LT(r.final_cost, r.initial_cost);
  EXPECT_EQ(r.pruned, 0);
  EXPECT_LT(maxError(g, truth), 0.3);  // of the 1 % scale and yaw biases, a few % is left
  EXPECT_DOUBLE_EQ(g.poses()[0].x, truth[0].x);  // the anchor does not move
  EXPECT_DOUBLE_EQ(g.poses()[0].yaw, truth[0].yaw);
  EXPECT_EQ(g.activeLoopEdges(), 1u);
}

TEST(PoseGraph, AWrongLoopEdgeLeavesTheGraphNearTheTruth) {
  const std::vector<Pose2D> truth = squareTruth();
  PoseGraph good = driftedSquare(truth, 2);
  const int last = static_cast<int>(truth.size()) - 1;
  good.addEdge(loopEdge(last, 0, between(truth[last], truth[0])));
  PoseGraph bad = good;
  good.optimize(OptimizerParams{});
  // A confident closure between opposite corners as if they were one place (a symmetric
  // world's classic mistake), added after the true one.
  ASSERT_TRUE(bad.addEdge(loopEdge(5, 25, Pose2D{0.0, 0.0, 0.0})));
  const OptimizeReport r = bad.optimize(OptimizerParams{});
  EXPECT_EQ(r.pruned, 1);
  EXPECT_FALSE(bad.edges().back().active);
  EXPECT_EQ(bad.activeLoopEdges(), 1u);
  EXPECT_LT(maxError(bad, truth), 0.3);
  for (size_t i = 0; i < truth.size(); ++i)
    EXPECT_NEAR(bad.poses()[i].x, good.poses()[i].x, 1e-3);
}

TEST(PoseGraph, TheHuberKernelAloneBoundsAWrongEdgesPull) {
  const std::vector<Pose2D> truth = squareTruth();
  PoseGraph robust = driftedSquare(truth, 3);
  robust.addEdge(loopEdge(39, 0, between(truth[39], truth[0])));
  PoseGraph plain = robust;
  robust.addEdge(loopEdge(5, 25, Pose2D{}));
  plain.addEdge(loopEdge(5, 25, Pose2D{}));
  OptimizerParams no_pruning;
  no_pruning.outlier_chi2 = 1e300;
  OptimizerParams least_squares = no_pruning;
  least_squares.huber_delta = 1e300;  // nothing is ever beyond the kernel: plain squares
  robust.optimize(no_pruning);
  plain.optimize(least_squares);
  // Without the kernel the two corners are dragged together (10 m apart in truth).
  EXPECT_GT(maxError(plain, truth), 3.0);
  EXPECT_LT(maxError(robust, truth), 0.5 * maxError(plain, truth));
}

TEST(PoseGraph, RefusesEdgesToMissingNodesOrWithNaN) {
  PoseGraph g;
  g.addNode(Pose2D{});
  g.addNode(Pose2D{1.0, 0.0, 0.0});
  GraphEdge e;
  e.from = 0;
  e.to = 2;
  EXPECT_FALSE(g.addEdge(e));
  e.to = 1;
  e.measurement.x = NAN;
  EXPECT_FALSE(g.addEdge(e));
  e.measurement.x = 1.0;
  EXPECT_TRUE(g.addEdge(e));
  EXPECT_EQ(g.optimize(OptimizerParams{}).pruned, 0);
}
