// Loop closure as in Karto / slam_toolbox: older keyframes near the current estimate (not
// the recent ones the submap already holds) form chains of consecutive keyframes; the
// current scan is matched against a local map made of a chain with a wide window, and a
// response at or above loop_match_minimum_response_fine makes a loop edge.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "coverage_nav/slam/scan_matcher.hpp"
#include "coverage_nav/slam/types.hpp"

namespace coverage_nav {
namespace slam {

struct LoopClosureParams {
  bool enabled = true;                   ///< do_loop_closing
  double search_maximum_distance = 4.0;  ///< m, loop_search_maximum_distance
  int minimum_chain_size = 5;            ///< loop_match_minimum_chain_size
  double minimum_response = 0.55;        ///< loop_match_minimum_response_fine, 0..1
  SearchWindow window{2.0, 0.2, 0.00349, 0.0349};  ///< loop_search_space_dimension / 2, ...
  double resolution = 0.05;              ///< m, loop_search_space_resolution
  double smear = 0.1;                    ///< m, loop_search_space_smear_deviation
  int exclude_recent = 15;               ///< the last N keyframes are never candidates
  double minimum_travel = 6.0;           ///< m of odometry path between a candidate and now
  int max_attempts = 2;                  ///< chains matched per keyframe, nearest first
  /// m of odometry travel after an accepted closure before the next search: the pass is
  /// tied to the old one already, and a search per keyframe would mostly re-find the same.
  double search_spacing = 1.0;           ///< loop_search_spacing; 0: search every keyframe
};

/// A run of consecutive old keyframes near the current estimate.
struct LoopCandidate {
  std::vector<int> chain;  ///< keyframe indices, ascending
  int anchor = -1;         ///< the chain's keyframe nearest to the current estimate
  double distance = 0.0;   ///< m, from the anchor to the current estimate
};

struct LoopClosure {
  int anchor = -1;        ///< the edge goes anchor -> current keyframe
  Pose2D pose;            ///< current keyframe in the map frame, given the chain's poses
  Matrix3 covariance;     ///< of pose, map frame
  double response = 0.0;
};

/// Candidate chains for keyframe `current` at `estimate`, nearest first; `path` holds each
/// keyframe's odometry path length from the start (m).
std::vector<LoopCandidate> findLoopCandidates(const std::vector<Pose2D>& poses,
                                              const std::vector<double>& path, int current,
                                              const Pose2D& estimate,
                                              const LoopClosureParams& params);

/// Matches `points` (base_link) against the chain's points (each keyframe's base_link points
/// at its pose), keeping reference points within `crop_radius` m of `estimate`; `matcher`
/// is the workspace its grids are built in.
std::optional<LoopClosure> matchLoopCandidate(
    const LoopCandidate& candidate, const std::vector<Pose2D>& poses,
    const std::vector<const std::vector<Point2>*>& keyframe_points,
    const std::vector<Point2>& points, const Pose2D& estimate, double crop_radius,
    const LoopClosureParams& params, ScanMatcher& matcher);

/// Points of keyframes `indices` in the map frame, within `radius` m of `centre`.
std::vector<Point2> gatherPoints(const std::vector<int>& indices, const std::vector<Pose2D>& poses,
                                 const std::vector<const std::vector<Point2>*>& keyframe_points,
                                 const Pose2D& centre, double radius);

}  // namespace slam
}  // namespace coverage_nav
