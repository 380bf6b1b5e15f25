// First stage of every scan: refuse what cannot be used (bad layout, blind scans) and
// split the rest into the points the matcher aligns and the beams the mapper rasterises.
// Ranges follow REP-117: NaN is no measurement, -inf too close, +inf no return in range.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "coverage_nav/slam/types.hpp"

namespace coverage_nav {
namespace slam {

struct RangeLimits {
  /// m, gmapping's maxRange: readings at or beyond it are "no return" (0: the scan's range_max).
  double max_range = 0.0;
  /// m, gmapping's maxUrange: hits beyond it are not matched or mapped as obstacles, and
  /// beams longer than it (or with no return) clear free space only up to it.
  double max_usable_range = 20.0;
  /// m: a hit whose bearing uncertainty (half the angle increment: a binned scan reports its
  /// nearest return at the bin's centre) can move it farther than this off its surface, at
  /// its range and incidence, weighs max_bearing_offset / that much as evidence of an
  /// obstacle: such hits land in front of walls seen at grazing angles. <= 0: all weigh 1.
  double max_bearing_offset = 0.025;  ///< (Slam sets half a map cell)
};

/// One beam as the occupancy mapper uses it, in the sensor frame.
struct MapBeam {
  float x = 0.0f;    ///< m, where the beam ends (its hit, or maxUrange along it)
  float y = 0.0f;
  bool hit = false;  ///< true: the end is an obstacle; false: only free space up to it
  float weight = 1.0f;  ///< of the hit, 0..1: less where its bearing error may move it off
};

/// A usable scan: matcher points in base_link, mapper beams in the sensor frame.
struct PreparedScan {
  std::vector<Point2> points;    ///< hits within maxUrange, base_link (m)
  std::vector<MapBeam> beams;    ///< every beam that says something about the map
  Pose2D sensor_pose;            ///< sensor in base_link
};

/// Checks a LaserScan's layout before conversion: "" if usable, else why not. The beam
/// count may differ by one from (angle_max - angle_min) / angle_increment + 1, since
/// 360-degree scanners (our cloud_filter among them) do not repeat the closing beam.
std::string checkScanLayout(double angle_min, double angle_max, double angle_increment,
                            size_t n_ranges, size_t n_intensities);

/// Fills `out` from `scan`, or returns why the scan is refused (no keyframe is made):
/// a non-finite or zero angle increment, a bad range band or sensor pose, no finite hit.
/// Up to 3 consecutive no-return beams between two hits are dropouts: they clear free
/// space only up to the nearer hit, not to maxUrange. Grazing hits weigh less (max_bearing_offset).
std::string prepareScan(const RangeScan& scan, const RangeLimits& limits, PreparedScan& out);

}  // namespace slam
}  // namespace coverage_nav
