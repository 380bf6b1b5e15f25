// Robot footprint: parsing the costmap_2d string form, padding, radii, placement.
#pragma once

#include <string>

#include "coverage_nav/navigation/types.hpp"

namespace coverage_nav {
namespace nav {

/**
 * Parses "[[x1, y1], [x2, y2], [x3, y3], ...]" (metres, base_link). Needs >= 3 points.
 * @return false with a readable reason in `error` when the text does not parse.
 */
bool parseFootprint(const std::string& text, Polygon& out, std::string& error);

/** A circle of `radius` as a 16-gon (costmap_2d's `robot_radius` fallback). */
Polygon circleFootprint(double radius);

/** Moves every vertex `padding` metres away from the axes (costmap_2d's footprint_padding). */
Polygon padFootprint(const Polygon& footprint, double padding);

/** Distance from the origin to the nearest edge. */
double inscribedRadius(const Polygon& footprint);
/** Distance from the origin to the farthest vertex. */
double circumscribedRadius(const Polygon& footprint);

/** The footprint placed at `pose` (world coordinates). */
Polygon placeFootprint(const Polygon& footprint, const Pose2D& pose);

}  // namespace nav
}  // namespace coverage_nav
