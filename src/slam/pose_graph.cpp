#include "coverage_nav/slam/pose_graph.hpp"

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>

namespace coverage_nav {
namespace slam {

namespace {

// Iteratively reweighted least squares: the Huber weight of a residual of chi^2 `c2`. Only
// loop edges go through the kernel: were the sequential chain robust too, a confident wrong
// closure could out-pull it (each stretched edge resisting with a bounded force) and fold
// the graph; the chain's edges are the trusted backbone the closures are judged against.
double huberWeight(const GraphEdge& e, double c2, double delta) {
  const double s = std::sqrt(c2);
  return e.kind != EdgeKind::kLoop || s <= delta ? 1.0 : delta / s;
}

double huberCost(const GraphEdge& e, double c2, double delta) {
  const double s = std::sqrt(c2);
  return e.kind != EdgeKind::kLoop || s <= delta ? c2 : 2.0 * delta * s - delta * delta;
}

}  // namespace

Vector3 edgeResidual(const Pose2D& xi, const Pose2D& xj, const Pose2D& z, Matrix3* a, Matrix3* b) {
  const double ci = std::cos(xi.yaw), si = std::sin(xi.yaw);
  const double cz = std::cos(z.yaw), sz = std::sin(z.yaw);
  const double dx = xj.x - xi.x, dy = xj.y - xi.y;
  const double lx = ci * dx + si * dy, ly = -si * dx + ci * dy;  // Ri^T (tj - ti)
  const double ux = lx - z.x, uy = ly - z.y;
  const Vector3 e(cz * ux + sz * uy, -sz * ux + cz * uy, normalizeAngle(xj.yaw - xi.yaw - z.yaw));
  if (a && b) {
    // Rz^T Ri^T and its derivative in theta_i applied to (tj - ti).
    const double r00 = cz * ci - sz * si, r01 = cz * si + sz * ci;
    const double r10 = -sz * ci - cz * si, r11 = -sz * si + cz * ci;
    const double dlx = -si * dx + ci * dy, dly = -ci * dx - si * dy;
    *a << -r00, -r01, cz * dlx + sz * dly,
          -r10, -r11, -sz * dlx + cz * dly,
          0.0, 0.0, -1.0;
    *b << r00, r01, 0.0,
          r10, r11, 0.0,
          0.0, 0.0, 1.0;
  }
  return e;
}

int PoseGraph::addNode(const Pose2D& initial) {
  poses_.push_back(initial);
  return static_cast<int>(poses_.size()) - 1;
}

bool PoseGraph::addEdge(const GraphEdge& edge) {
  const int n = static_cast<int>(poses_.size());
  if (edge.from < 0 || edge.to < 0 || edge.from >= n || edge.to >= n || edge.from == edge.to ||
      !edge.information.allFinite() || !edge.measurement.isFinite())
    return false;
  edges_.push_back(edge);
  return true;
}

double PoseGraph::chi2(const GraphEdge& edge) const {
  const Vector3 e = edgeResidual(poses_[edge.from], poses_[edge.to], edge.measurement);
  return e.dot(edge.information * e);
}

size_t PoseGraph::activeLoopEdges() const {
  return std::count_if(edges_.begin(), edges_.end(), [](const GraphEdge& e) {
    return e.active && e.kind == EdgeKind::kLoop;
  });
}

double PoseGraph::robustCost(double delta) const {
  double cost = 0.0;
  for (const GraphEdge& e : edges_)
    if (e.active) cost += huberCost(e, chi2(e), delta);
  return cost;
}

void PoseGraph::normalEquations(const OptimizerParams& params, Eigen::SparseMatrix<double>& h,
                                Eigen::VectorXd& g) const {
  const int n = static_cast<int>(poses_.size()) - 1;  // node 0 is not a variable
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(edges_.size() * 36);
  g = Eigen::VectorXd::Zero(3 * n);
  for (const GraphEdge& edge : edges_) {
    if (!edge.active) continue;
    Matrix3 a, b;
    const Vector3 e = edgeResidual(poses_[edge.from], poses_[edge.to], edge.measurement, &a, &b);
    const Matrix3 w = edge.information * huberWeight(edge, e.dot(edge.information * e), params.huber_delta);
    const Matrix3* jac[2] = {&a, &b};
    const int var[2] = {edge.from - 1, edge.to - 1};  // -1: the fixed node
    for (int p = 0; p < 2; ++p) {
      if (var[p] < 0) continue;
      g.segment<3>(3 * var[p]) += jac[p]->transpose() * w * e;
      for (int q = 0; q < 2; ++q) {
        if (var[q] < 0) continue;
        const Matrix3 block = jac[p]->transpose() * w * *jac[q];
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c) triplets.emplace_back(3 * var[p] + r, 3 * var[q] + c, block(r, c));
      }
    }
  }
  h.resize(3 * n, 3 * n);
  h.setFromTriplets(triplets.begin(), triplets.end());
}

bool PoseGraph::dampedStep(const Eigen::SparseMatrix<double>& h, const Eigen::VectorXd& g,
                           double huber_delta, Solver& solver, bool& analysed, double& lambda,
                           double& cost, double& step) {
  const int n = static_cast<int>(poses_.size()) - 1;
  const Eigen::VectorXd diag = h.diagonal();
  const std::vector<Pose2D> saved = poses_;
  // Levenberg-Marquardt: retry with more damping until the robust cost goes down.
  for (; lambda < 1e6; lambda *= 10.0) {
    Eigen::SparseMatrix<double> damped = h;
    for (int k = 0; k < 3 * n; ++k) damped.coeffRef(k, k) += lambda * diag(k) + 1e-9;
    if (!analysed) solver.analyzePattern(damped), analysed = true;  // same pattern each time
    solver.factorize(damped);
    if (solver.info() != Eigen::Success) continue;
    const Eigen::VectorXd dx = solver.solve(-g);
    if (!dx.allFinite()) continue;
    for (int k = 0; k < n; ++k)
      poses_[k + 1] = {saved[k + 1].x + dx(3 * k), saved[k + 1].y + dx(3 * k + 1),
                       normalizeAngle(saved[k + 1].yaw + dx(3 * k + 2))};
    const double next = robustCost(huber_delta);
    if (next <= cost) {
      const bool improved = cost - next > 1e-12 * std::max(1.0, cost);
      cost = next;
      step = dx.lpNorm<Eigen::Infinity>();
      lambda = std::max(lambda * 0.1, 1e-9);
      return improved;
    }
    poses_ = saved;
  }
  return false;
}

int PoseGraph::solve(const OptimizerParams& params, double& cost_before, double& cost_after) {
  cost_before = cost_after = robustCost(params.huber_delta);
  if (poses_.size() < 2) return 0;
  Solver solver;
  bool analysed = false;
  double lambda = 1e-6;
  int it = 0;
  while (it < params.max_iterations) {
    ++it;
    Eigen::SparseMatrix<double> h;
    Eigen::VectorXd g;
    normalEquations(params, h, g);
    double step = 0.0;
    if (!dampedStep(h, g, params.huber_delta, solver, analysed, lambda, cost_after, step) ||
        step < params.tolerance)
      break;
  }
  return it;
}

OptimizeReport PoseGraph::optimize(const OptimizerParams& params) {
  OptimizeReport report;
  double before = 0.0, after = 0.0;
  report.iterations = solve(params, before, after);
  report.initial_cost = before;
  // A wrong closure pulls the graph only as hard as the Huber kernel lets it, so after the
  // solve it stands out: switch off the worst loop edge beyond the bound, solve, repeat.
  for (;;) {
    GraphEdge* worst = nullptr;
    double worst_chi2 = params.outlier_chi2;
    for (GraphEdge& e : edges_) {
      if (!e.active || e.kind != EdgeKind::kLoop) continue;
      const double c2 = chi2(e);
      if (c2 > worst_chi2) worst_chi2 = c2, worst = &e;
    }
    if (!worst) break;
    worst->active = false;
    ++report.pruned;
    double b2 = 0.0;
    report.iterations += solve(params, b2, after);
  }
  report.final_cost = after;
  return report;
}

}  // namespace slam
}  // namespace coverage_nav
