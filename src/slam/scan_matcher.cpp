#include "coverage_nav/slam/scan_matcher.hpp"

#include <algorithm>
#include <cmath>

namespace coverage_nav {
namespace slam {

namespace {

// Pooled levels are built up to this depth at most: 2^8 cells (12.8 m at 5 cm) per block.
constexpr int kMaxDepth = 8;

int depthFor(double window, double resolution) {
  const int cells = static_cast<int>(std::ceil(window / resolution));
  int depth = 0;
  while (depth < kMaxDepth && (1 << depth) < 2 * cells + 1) ++depth;
  return depth;
}

}  // namespace

ScanMatcher::ScanMatcher(const std::vector<Point2>& reference, double resolution, double smear,
                         double max_linear_window) {
  reset(reference, resolution, smear, max_linear_window);
}

void ScanMatcher::reset(const std::vector<Point2>& reference, double resolution, double smear,
                        double max_linear_window) {
  smear_ = smear;
  max_linear_window_ = max_linear_window;
  const int depth = depthFor(max_linear_window, resolution);
  // The margin keeps every point of a scan in the window near the reference on the grid.
  grid_.build(reference, resolution, smear, max_linear_window + 3.0 * smear, 1 << depth);
  if (!grid_.empty()) pooled_.build(grid_, depth);
}

double ScanMatcher::response(const std::vector<Point2>& points, const Pose2D& pose) const {
  return meanResponse(grid_, points, pose);
}

MatchResult ScanMatcher::match(const std::vector<Point2>& points, const Pose2D& prior,
                               const SearchWindow& window, double min_response) const {
  MatchResult out;
  if (empty() || points.empty()) return out;
  SearchWindow w = window;
  w.linear = std::min(w.linear, max_linear_window_);
  // The quantised lattice score runs a little below the interpolated response: search
  // with a slightly lower bar and decide on the refined response.
  const DiscreteMatch coarse = branchAndBound(grid_, pooled_, points, prior, w, 0.8 * min_response);
  if (!coarse.found) return out;
  const double cell = grid_.resolution();
  out.pose = refinePose(grid_, points, coarse.pose, 1.5 * cell, 2.0 * w.angle_step_max);
  out.response = meanResponse(grid_, points, out.pose);
  out.found = out.response >= min_response;
  out.covariance = matchCovariance(grid_, points, out.pose, smear_);
  return out;
}

}  // namespace slam
}  // namespace coverage_nav
