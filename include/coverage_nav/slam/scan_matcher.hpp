// Correlative scan matching (Olson, ICRA 2009): the pose of a scan against a reference
// (a submap of recent keyframes, or an older chain of keyframes for loop closure) that
// maximises the summed likelihood-grid value of its points, found by an exhaustive but
// branch-and-bound-pruned search over a window in x, y, yaw around a prior, then refined
// below the cell size by Gauss-Newton on point-to-line distances looked up in the grid.
#pragma once

#include <vector>

#include "coverage_nav/slam/likelihood_grid.hpp"
#include "coverage_nav/slam/types.hpp"

namespace coverage_nav {
namespace slam {

/// Where to look around the prior (slam_toolbox's names in the node's parameters).
struct SearchWindow {
  double linear = 0.4;              ///< m, half-width in x and in y
  double angular = 0.2;             ///< rad, half-width in yaw (coarse_search_angle_offset)
  double angle_step_min = 0.00349;  ///< rad, finest yaw step (fine_search_angle_offset)
  double angle_step_max = 0.0349;   ///< rad, coarsest yaw step (coarse_angle_resolution)
};

struct MatchResult {
  bool found = false;  ///< false: nothing in the window scored min_response
  Pose2D pose;         ///< base_link in the reference's frame
  double response = 0.0;  ///< mean grid value at the points at `pose`, 0..1
  Matrix3 covariance = Matrix3::Identity();  ///< of pose (x, y, yaw), reference frame
};

/// A branch-and-bound result on the discrete search lattice.
struct DiscreteMatch {
  bool found = false;
  Pose2D pose;
  double score = 0.0;  ///< mean quantised grid value at the points, 0..1
};

class ScanMatcher {
 public:
  ScanMatcher() = default;
  /// Grids of the reference points (reference frame) for windows up to max_linear_window m.
  ScanMatcher(const std::vector<Point2>& reference, double resolution, double smear,
              double max_linear_window);
  /// The same for another reference, reusing this matcher's buffers (one per search kind
  /// lives as long as the SLAM front end: no fresh megabytes per keyframe).
  void reset(const std::vector<Point2>& reference, double resolution, double smear,
             double max_linear_window);

  bool empty() const { return grid_.empty(); }
  const LikelihoodGrid& grid() const { return grid_; }

  /// Best pose of `points` (base_link) within `window` of `prior`; found only if its
  /// response is at least min_response.
  MatchResult match(const std::vector<Point2>& points, const Pose2D& prior,
                    const SearchWindow& window, double min_response = 0.0) const;

  /// Mean interpolated grid value of `points` placed at `pose`, 0..1.
  double response(const std::vector<Point2>& points, const Pose2D& pose) const;

 private:
  double smear_ = 0.1;
  double max_linear_window_ = 0.0;
  LikelihoodGrid grid_;
  PrecomputedGrids pooled_;
};

// The stages of match(), exposed for the tests.

/// Branch and bound over the lattice: yaw steps from the points' reach, x/y steps of one cell.
DiscreteMatch branchAndBound(const LikelihoodGrid& grid, const PrecomputedGrids& pooled,
                             const std::vector<Point2>& points, const Pose2D& prior,
                             const SearchWindow& window, double min_score);

/// Gauss-Newton on point-to-line distances to the grid's nearest reference points; the
/// result must stay within max_shift m and max_turn rad of `start`, else `start` is returned.
Pose2D refinePose(const LikelihoodGrid& grid, const std::vector<Point2>& points,
                  const Pose2D& start, double max_shift, double max_turn);

/// Covariance of a matched pose from the point-to-line normal equations at it (large along
/// directions the geometry leaves free).
Matrix3 matchCovariance(const LikelihoodGrid& grid, const std::vector<Point2>& points,
                        const Pose2D& pose, double smear);

double meanResponse(const LikelihoodGrid& grid, const std::vector<Point2>& points,
                    const Pose2D& pose);

}  // namespace slam
}  // namespace coverage_nav
