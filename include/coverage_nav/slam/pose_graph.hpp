// The back end: a graph of SE(2) keyframe poses tied by relative-pose edges (sequential
// ones from scan-to-submap matching, loop ones from loop closure), optimised by
// Levenberg-Marquardt over a sparse Cholesky factorisation (Eigen's SimplicialLDLT) with
// the first node held fixed. Loop edges go through a Huber kernel, and those that stay far
// outside their covariance after the robust solve are switched off, so that one wrong
// closure bends the graph only until it is found out.
#pragma once

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <vector>

#include "coverage_nav/slam/types.hpp"

namespace coverage_nav {
namespace slam {

enum class EdgeKind { kSequential, kLoop };

struct GraphEdge {
  int from = 0;              ///< node i
  int to = 0;                ///< node j
  Pose2D measurement;        ///< pose of j in the frame of i
  Matrix3 information = Matrix3::Identity();  ///< inverse covariance of the measurement
  EdgeKind kind = EdgeKind::kSequential;
  bool active = true;        ///< false once rejected as an outlier
};

struct OptimizerParams {
  int max_iterations = 30;
  double huber_delta = 1.0;     ///< loop edges: residuals beyond this many sigma weigh linearly
  double outlier_chi2 = 25.0;   ///< a loop edge's chi^2 above this after a solve: switched off
  double tolerance = 1e-7;      ///< stop when the step is smaller (m, rad)
};

struct OptimizeReport {
  int iterations = 0;
  double initial_cost = 0.0;  ///< robust cost before
  double final_cost = 0.0;    ///< and after
  int pruned = 0;             ///< loop edges switched off by this call
};

class PoseGraph {
 public:
  /// Adds a node at its initial estimate; returns its index. Node 0 is the fixed anchor.
  int addNode(const Pose2D& initial);
  /// Adds an edge between existing nodes (ignored, returning false, otherwise).
  bool addEdge(const GraphEdge& edge);

  size_t nodeCount() const { return poses_.size(); }
  const std::vector<Pose2D>& poses() const { return poses_; }
  const std::vector<GraphEdge>& edges() const { return edges_; }
  void setPose(int node, const Pose2D& pose) { poses_.at(node) = pose; }

  /// Squared Mahalanobis residual of an edge at the current poses.
  double chi2(const GraphEdge& edge) const;
  size_t activeLoopEdges() const;

  /// Optimises all poses but node 0's, then prunes inconsistent loop edges and re-solves.
  OptimizeReport optimize(const OptimizerParams& params);

 private:
  using Solver = Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>;
  int solve(const OptimizerParams& params, double& cost_before, double& cost_after);
  /// Gauss-Newton system of the robustly weighted edges over nodes 1..n-1.
  void normalEquations(const OptimizerParams& params, Eigen::SparseMatrix<double>& h,
                       Eigen::VectorXd& g) const;
  /// One accepted LM step (poses updated, cost and step size out), or false: converged.
  bool dampedStep(const Eigen::SparseMatrix<double>& h, const Eigen::VectorXd& g,
                  double huber_delta, Solver& solver, bool& analysed, double& lambda,
                  double& cost, double& step);
  double robustCost(double huber_delta) const;

  std::vector<Pose2D> poses_;
  std::vector<GraphEdge> edges_;
};

/// Residual e = Z^-1 (Xi^-1 Xj) as (x, y, yaw), with its Jacobians w.r.t. xi and xj.
Vector3 edgeResidual(const Pose2D& xi, const Pose2D& xj, const Pose2D& z, Matrix3* a = nullptr,
                     Matrix3* b = nullptr);

}  // namespace slam
}  // namespace coverage_nav
