// Reading move_base's parameters on the ROS side: one snapshot of the node's namespace and of
// the robot description (/robot), read by the ROS-free nav_config.hpp with
// ros-planning/navigation's names; the start-up warnings (deprecated names, pre-Hydro
// costmaps, the one list of ignored parameters) printed as the real nodes print theirs.
#pragma once

#include <string>
#include <vector>

#include "coverage_nav/navigation/nav_config.hpp"

namespace coverage_nav {
namespace nav {

/**
 * This node's configuration (its private namespace and /robot). Prints the warnings with
 * ROS_WARN, each once, and the ignored parameters in one warning. Throws ConfigError.
 */
MoveBaseConfig loadMoveBaseConfig();

}  // namespace nav
}  // namespace coverage_nav
