// The inflation the navigation gtests share: config/navigation/costmap_common.yaml's
// inflation_radius and cost_scaling_factor round a footprint of the given inscribed radius
// (0.42: config/robot.yaml's 0.84 m wide body).
#pragma once

#include "coverage_nav/navigation/layers.hpp"

namespace coverage_nav {
namespace nav {

inline InflationParams panther(double inscribed_radius = 0.42) {
  InflationParams p;
  p.inflation_radius = 1.0;
  p.cost_scaling_factor = 3.0;
  p.inscribed_radius = inscribed_radius;
  return p;
}

}  // namespace nav
}  // namespace coverage_nav
