#include "coverage_nav/slam/loop_closure.hpp"

#include <algorithm>
#include <cmath>

namespace coverage_nav {
namespace slam {

std::vector<LoopCandidate> findLoopCandidates(const std::vector<Pose2D>& poses,
                                              const std::vector<double>& path, int current,
                                              const Pose2D& estimate,
                                              const LoopClosureParams& params) {
  std::vector<LoopCandidate> out;
  const int last = current - std::max(params.exclude_recent, 1) - 1;
  LoopCandidate run;
  auto close_run = [&]() {
    if (static_cast<int>(run.chain.size()) >= params.minimum_chain_size) out.push_back(run);
    run = LoopCandidate{};
  };
  for (int k = 0; k <= last && k < static_cast<int>(poses.size()); ++k) {
    const double d = std::hypot(poses[k].x - estimate.x, poses[k].y - estimate.y);
    // Travel, not index, tells a revisit from a stop: a robot turning on the spot piles up
    // keyframes that are near in space and in path, and those are the submap's business.
    const bool candidate = d <= params.search_maximum_distance &&
                           path[current] - path[k] >= params.minimum_travel;
    if (!candidate) {
      close_run();
      continue;
    }
    if (run.chain.empty() || d < run.distance) run.anchor = k, run.distance = d;
    run.chain.push_back(k);
  }
  close_run();
  std::sort(out.begin(), out.end(), [](const LoopCandidate& a, const LoopCandidate& b) {
    return a.distance < b.distance;
  });
  return out;
}

std::vector<Point2> gatherPoints(const std::vector<int>& indices, const std::vector<Pose2D>& poses,
                                 const std::vector<const std::vector<Point2>*>& keyframe_points,
                                 const Pose2D& centre, double radius) {
  std::vector<Point2> out;
  const double r2 = radius * radius;
  for (int k : indices) {
    for (const Point2& p : *keyframe_points[k]) {
      const Point2 q = transformPoint(poses[k], p);
      const double dx = q.x - centre.x, dy = q.y - centre.y;
      if (dx * dx + dy * dy <= r2) out.push_back(q);
    }
  }
  return out;
}

std::optional<LoopClosure> matchLoopCandidate(
    const LoopCandidate& candidate, const std::vector<Pose2D>& poses,
    const std::vector<const std::vector<Point2>*>& keyframe_points,
    const std::vector<Point2>& points, const Pose2D& estimate, double crop_radius,
    const LoopClosureParams& params, ScanMatcher& matcher) {
  const std::vector<Point2> reference =
      gatherPoints(candidate.chain, poses, keyframe_points, estimate, crop_radius);
  if (reference.empty()) return std::nullopt;
  matcher.reset(reference, params.resolution, params.smear, params.window.linear);
  const MatchResult m = matcher.match(points, estimate, params.window, params.minimum_response);
  if (!m.found) return std::nullopt;
  return LoopClosure{candidate.anchor, m.pose, m.covariance, m.response};
}

}  // namespace slam
}  // namespace coverage_nav
