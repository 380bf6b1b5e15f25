// The localizer's parameters with amcl's (ros-planning/navigation noetic) names, meanings
// and defaults, read from a snapshot of the node's namespace (param_tree.hpp), ROS-free.
// Started as `amcl` (__name:=amcl, or launch/localization.launch) it reads /amcl/*.
// odom_model_type diff and diff-corrected are implemented, laser_model_type likelihood_field;
// other values (omni, beam, likelihood_field_prob, ...) are refused with a ConfigError. What
// amcl reads but the localizer does not use (odom_alpha5, laser_z_short, beam skipping, ...) is
// left unused, for the one "ignored parameters" warning at start-up.
#pragma once

#include <Eigen/Core>
#include <string>

#include "coverage_nav/localizer/localizer.hpp"
#include "coverage_nav/navigation/param_tree.hpp"

namespace coverage_nav {
namespace localizer {

using coverage_nav::ConfigError;
using coverage_nav::ParamReader;
using coverage_nav::ParamValue;

struct NodeParams {
  LocalizerParams filter;
  std::string global_frame_id = "map";
  std::string odom_frame_id = "odom";
  std::string base_frame_id = "base_link";
  double transform_tolerance = 0.1;  ///< s, map→odom is stamped this far in the future
  bool tf_broadcast = true;          ///< false: publish poses only (e.g. beside fake_localization)
  Pose2D initial_pose;               ///< initial_pose_x / _y / _a
  Eigen::Matrix3d initial_cov = Eigen::Vector3d(0.25, 0.25, 0.0685).asDiagonal();
};

/// Reads every parameter (amcl's names and defaults; ours: recovery_candidates,
/// min_effective_fraction, seed, off or 0 by default as amcl has none). Throws ConfigError.
NodeParams readAmclParams(ParamReader& params);

/// Every effective value, one `name: value` line each (localizer --print-params).
std::string describe(const NodeParams& params);

}  // namespace localizer
}  // namespace coverage_nav
