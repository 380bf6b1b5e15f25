// Keep-out layer: every cell whose centre lies outside a polygon (the coverage area) is
// lethal, so that inflation keeps the whole footprint inside it. No polygon: the layer is
// off and paints nothing. The polygon is given in the costmap's global frame; the ROS side
// transforms /coverage_area (in `map`) into it, again whenever that transform moves.
#pragma once

#include <string>
#include <vector>

#include "coverage_nav/navigation/layers.hpp"

namespace coverage_nav {
namespace nav {

/** Why a polygon cannot be a keep-out area: "" when it can (>= 3 finite vertices, area > 0). */
std::string checkKeepOutArea(const Polygon& area);

/** Even-odd point-in-polygon test (the rule the layer rasterizes with). */
bool insidePolygon(const Polygon& poly, double x, double y);

/** Distance (m) from (x, y) to the nearest edge of the polygon, negative outside it. */
double signedDistanceInside(const Polygon& poly, double x, double y);

class KeepOutLayer : public Layer {
 public:
  /**
   * Sets the area (costmap global frame). A polygon that checkKeepOutArea refuses leaves
   * the previous area in place and returns false with the reason in `why`. Moves smaller
   * than `tolerance` (m, every vertex) keep the old area and repaint nothing.
   */
  bool setArea(const Polygon& area, std::string* why = nullptr, double tolerance = 1e-4);
  /** No area: the layer is off (the cells it made lethal are repainted). */
  void clearArea();
  bool active() const { return !area_.empty(); }
  const Polygon& area() const { return area_; }
  /** True when a disc of `radius` at (x, y) does not fit inside the area (false when off). */
  bool blocks(double x, double y, double radius) const {
    return active() && signedDistanceInside(area_, x, y) < radius;
  }

  void matchSize(const Costmap2D& master) override;
  void shiftOrigin(const Costmap2D& master) override { matchSize(master); }
  void updateBounds(const Costmap2D& master, CellBounds& bounds) override;
  void updateCosts(Costmap2D& master, const CellBounds& bounds) override;
  // reset() (clear costmaps) keeps the area: it is not sensor data.

 private:
  /** outside_[cell] = 1 where the master cell centre lies outside the area (scanlines). */
  void rasterize(const Costmap2D& master);
  Polygon area_;
  std::vector<uint8_t> outside_;
  std::vector<double> crossings_;
  bool dirty_ = false;
};

}  // namespace nav
}  // namespace coverage_nav
