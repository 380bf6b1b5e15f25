// Occupancy grid with a precomputed Euclidean distance map: the "likelihood field" of
// Thrun, Burgard & Fox, Probabilistic Robotics (2005), §6.4. ROS-free.
#pragma once

#include <cstdint>
#include <vector>

#include "coverage_nav/localizer/pose2d.hpp"

namespace coverage_nav {
namespace localizer {

/// Geometry of a grid as in nav_msgs/OccupancyGrid: cell (ix, iy) has its lower-left
/// corner at origin + (ix, iy) * resolution; data is row-major with row 0 at the lowest y.
/// Only an unrotated origin is supported (as map_server's users do).
struct GridGeometry {
  int width = 0;
  int height = 0;
  double resolution = 0.05;  ///< m per cell
  double origin_x = 0.0;     ///< m
  double origin_y = 0.0;     ///< m

  bool contains(int ix, int iy) const { return ix >= 0 && iy >= 0 && ix < width && iy < height; }
  int index(int ix, int iy) const { return iy * width + ix; }
  int cellX(double x) const;
  int cellY(double y) const;
  double centreX(int ix) const { return origin_x + (ix + 0.5) * resolution; }
  double centreY(int iy) const { return origin_y + (iy + 0.5) * resolution; }
};

/// Thresholds on ROS occupancy values (0..100, -1 unknown), as map_server's trinary output.
constexpr int kOccupiedAtLeast = 65;
constexpr int kFreeAtMost = 25;

/// The map as the laser model sees it: the distance (m) from each cell centre to the
/// nearest occupied cell centre, clipped at max_dist, and the list of free cells.
class LikelihoodField {
 public:
  LikelihoodField() = default;

  /// @param occupancy ROS occupancy values, width*height of them.
  /// @param max_dist  m, distances are clipped here (laser_likelihood_max_dist).
  LikelihoodField(const GridGeometry& geometry, const std::vector<int8_t>& occupancy,
                  double max_dist);

  const GridGeometry& geometry() const { return geometry_; }
  double maxDistance() const { return max_dist_; }
  bool empty() const { return geometry_.width == 0 || geometry_.height == 0; }

  /// Distance (m) of cell (ix, iy) to the nearest obstacle; max_dist outside the map.
  double cellDistance(int ix, int iy) const;
  /// Distance (m) of the cell holding (x, y) to the nearest obstacle.
  double distance(double x, double y) const;
  /// True when (x, y) lies in a known-free cell.
  bool isFree(double x, double y) const;
  /// True when (x, y) lies in an occupied cell (false off the map).
  bool isOccupied(double x, double y) const;

  /// Flat indices of the free cells (where global localization may put particles).
  const std::vector<int>& freeCells() const { return free_cells_; }
  /// Row-major distances of all cells (for models that precompute per-cell tables).
  const std::vector<float>& distances() const { return distance_; }

 private:
  GridGeometry geometry_;
  double max_dist_ = 0.0;
  std::vector<float> distance_;
  std::vector<uint8_t> free_, occupied_;
  std::vector<int> free_cells_;
};

/// Exact squared Euclidean distance transform (Felzenszwalb & Huttenlocher, "Distance
/// Transforms of Sampled Functions", 2012) of a binary grid, in cells².
/// @param seeds width*height flags; non-zero cells are at distance 0.
/// @return width*height squared distances; a huge value where no seed exists at all.
std::vector<double> squaredDistanceTransform(const std::vector<uint8_t>& seeds, int width,
                                             int height);

}  // namespace localizer
}  // namespace coverage_nav
