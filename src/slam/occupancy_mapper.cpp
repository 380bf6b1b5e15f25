#include "coverage_nav/slam/occupancy_mapper.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace coverage_nav {
namespace slam {

namespace {

// A map bigger than this (in cells) is refused: its bounding box came from corrupt poses.
constexpr double kMaxCells = 400.0e6;

struct Extent {
  double x0, y0, x1, y1;
  void add(double x, double y) {
    x0 = std::min(x0, x), y0 = std::min(y0, y);
    x1 = std::max(x1, x), y1 = std::max(y1, y);
  }
};

Extent dataExtent(const std::vector<MapKeyframe>& keyframes, const MapperParams& p) {
  Extent e{p.xmin, p.ymin, p.xmax, p.ymax};
  for (const MapKeyframe& k : keyframes) {
    const Pose2D sensor = compose(k.pose, k.scan->sensor_pose);
    e.add(sensor.x, sensor.y);
    for (const MapBeam& b : k.scan->beams) {
      const Point2 q = transformPoint(sensor, Point2{b.x, b.y});
      e.add(q.x, q.y);
    }
  }
  return e;
}

// Log-odds accumulated as hits * 1 - misses * t / (1 - t): positive exactly when the hit
// share exceeds t = occ_thresh, so the trinary threshold is gmapping's and sits at 0. A hit
// whose bearing may have moved it off its surface counts as a fraction of a hit.
class LogOddsRaster {
 public:
  LogOddsRaster(const localizer::GridGeometry& g, double occ_thresh)
      : g_(g), miss_(-occ_thresh / (1.0 - occ_thresh)),
        odds_(static_cast<size_t>(g.width) * g.height, 0.0f),
        seen_(odds_.size(), 0) {}

  void castBeam(int x0, int y0, int x1, int y1, bool hit, float weight) {
    // Bresenham's line from the sensor's cell to the end cell; the end is the hit.
    const int dx = std::abs(x1 - x0), dy = -std::abs(y1 - y0);
    const int sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
    int err = dx + dy;
    for (;;) {
      const bool end = x0 == x1 && y0 == y1;
      update(x0, y0, end && hit ? weight : miss_);
      if (end) return;
      const int e2 = 2 * err;
      if (e2 >= dy) err += dy, x0 += sx;
      if (e2 <= dx) err += dx, y0 += sy;
    }
  }

  std::vector<int8_t> trinary() const {
    std::vector<int8_t> out(odds_.size(), -1);
    for (size_t i = 0; i < odds_.size(); ++i)
      if (seen_[i]) out[i] = odds_[i] > 0.0f ? 100 : 0;
    return out;
  }

 private:
  void update(int ix, int iy, float delta) {
    if (!g_.contains(ix, iy)) return;
    const size_t i = static_cast<size_t>(g_.index(ix, iy));
    odds_[i] += delta;
    seen_[i] = 1;
  }

  localizer::GridGeometry g_;
  float miss_;
  std::vector<float> odds_;
  std::vector<uint8_t> seen_;
};

}  // namespace

OccupancyGridData buildOccupancyGrid(const std::vector<MapKeyframe>& keyframes,
                                     const MapperParams& p) {
  OccupancyGridData out;
  const Extent e = dataExtent(keyframes, p);
  const double res = p.resolution;
  localizer::GridGeometry& g = out.geometry;
  g.resolution = res;
  // Origins on multiples of the cell size keep successive maps' cells aligned.
  g.origin_x = std::floor(e.x0 / res) * res;
  g.origin_y = std::floor(e.y0 / res) * res;
  const double w = std::ceil((e.x1 - g.origin_x) / res) + 1.0;
  const double h = std::ceil((e.y1 - g.origin_y) / res) + 1.0;
  if (!(w * h <= kMaxCells)) {
    g.width = g.height = 0;
    return out;
  }
  g.width = static_cast<int>(w);
  g.height = static_cast<int>(h);
  LogOddsRaster raster(g, p.occ_thresh);
  for (const MapKeyframe& k : keyframes) {
    const Pose2D sensor = compose(k.pose, k.scan->sensor_pose);
    const int sx = g.cellX(sensor.x), sy = g.cellY(sensor.y);
    for (const MapBeam& b : k.scan->beams) {
      const Point2 q = transformPoint(sensor, Point2{b.x, b.y});
      raster.castBeam(sx, sy, g.cellX(q.x), g.cellY(q.y), b.hit, b.weight);
    }
  }
  out.data = raster.trinary();
  return out;
}

}  // namespace slam
}  // namespace coverage_nav
