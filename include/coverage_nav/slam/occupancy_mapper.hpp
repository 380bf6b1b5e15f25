// The map users see: every keyframe's beams ray-cast (Bresenham) from its sensor at its
// optimised pose into a log-odds raster, rebuilt from scratch so that a loop closure's
// corrections reach the whole map. The output is trinary like gmapping's: -1 never seen,
// 100 occupied, 0 free; the raster covers xmin..xmax, ymin..ymax and grows to the data.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "coverage_nav/localizer/map/likelihood_field.hpp"
#include "coverage_nav/slam/scan_preparation.hpp"
#include "coverage_nav/slam/types.hpp"

namespace coverage_nav {
namespace slam {

struct MapperParams {
  double resolution = 0.05;  ///< m per cell (delta)
  double xmin = -10.0;       ///< m, the raster covers at least [xmin, xmax] x [ymin, ymax]
  double ymin = -10.0;
  double xmax = 10.0;
  double ymax = 10.0;
  /// gmapping's occ_thresh: a cell is occupied when more than this share of the beams that
  /// reached it ended in it.
  double occ_thresh = 0.25;
};

/// A keyframe as the mapper needs it: base_link's pose in the map and its beams.
struct MapKeyframe {
  Pose2D pose;
  std::shared_ptr<const PreparedScan> scan;
};

struct OccupancyGridData {
  localizer::GridGeometry geometry;
  std::vector<int8_t> data;  ///< row-major from the origin: -1, 0 or 100
};

OccupancyGridData buildOccupancyGrid(const std::vector<MapKeyframe>& keyframes,
                                     const MapperParams& params);

}  // namespace slam
}  // namespace coverage_nav
