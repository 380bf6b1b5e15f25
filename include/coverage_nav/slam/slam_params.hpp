// Every setting of the SLAM core in one struct, and the check that refuses unusable values
// by the name the node reads them under (gmapping's, slam_toolbox's, amcl's initial pose).
#pragma once

#include <string>
#include <vector>

#include "coverage_nav/slam/keyframe_policy.hpp"
#include "coverage_nav/slam/loop_closure.hpp"
#include "coverage_nav/slam/occupancy_mapper.hpp"
#include "coverage_nav/slam/pose_graph.hpp"
#include "coverage_nav/slam/scan_matcher.hpp"
#include "coverage_nav/slam/scan_preparation.hpp"

namespace coverage_nav {
namespace slam {

struct SlamParams {
  /// The robot's start (where odometry reads zero) in the map frame (initial_pose_x/_y/_a):
  /// the map->odom correction before any scan. 0: the map frame is odom's at the start.
  Pose2D initial_pose;
  RangeLimits range;       ///< maxRange, maxUrange
  UpdatePolicy update;     ///< linearUpdate, angularUpdate, temporalUpdate
  double minimum_score = 0.25;     ///< minimumScore: response (0..1) below which the
                                   ///< sequential match is not trusted (odometry is used)
  double match_resolution = 0.05;  ///< m, correlation_search_space_resolution
  double match_smear = 0.1;        ///< m, correlation_search_space_smear_deviation
  SearchWindow match_window;       ///< correlation_search_space_dimension / 2, yaw window
  int scan_buffer_size = 15;                      ///< keyframes in the matching submap
  double scan_buffer_maximum_scan_distance = 10.0;  ///< m, farther ones leave the submap
  LoopClosureParams loop;
  OptimizerParams optimizer;
  MapperParams map;        ///< delta, xmin..ymax, occ_thresh
};

/// One message per unusable value, each naming its parameter ("delta must be > 0, got -1").
std::vector<std::string> validateParams(const SlamParams& params);

}  // namespace slam
}  // namespace coverage_nav
