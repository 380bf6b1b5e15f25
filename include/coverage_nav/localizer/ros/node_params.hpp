// Parameters of the localizer node, read once from its private namespace with amcl's names
// (amcl_params.hpp; config/localizer.yaml lists ours with units): /amcl/* when it runs as amcl.
#pragma once

#include <ros/node_handle.h>

#include "coverage_nav/localizer/amcl_params.hpp"

namespace coverage_nav {
namespace localizer {

/// Reads every parameter of the node's namespace; prints the deprecation notes and the one
/// "ignored parameters" warning. Throws ConfigError for a value that cannot be used.
NodeParams loadNodeParams(const ros::NodeHandle& private_nh);

}  // namespace localizer
}  // namespace coverage_nav
