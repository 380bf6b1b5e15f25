// Keep-out layer: scanline rasterization of the area (even-odd rule at cell centres), cells
// outside painted lethal. The mask is rebuilt only when the area or the grid moves.
#include "coverage_nav/navigation/keepout.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace coverage_nav {
namespace nav {

std::string checkKeepOutArea(const Polygon& area) {
  if (area.size() < 3)
    return "a keep-out area needs at least 3 vertices, got " + std::to_string(area.size());
  double twice_area = 0.0;
  for (size_t i = 0; i < area.size(); ++i) {
    const Point2D& a = area[i];
    const Point2D& b = area[(i + 1) % area.size()];
    if (!std::isfinite(a.x) || !std::isfinite(a.y))
      return "vertex " + std::to_string(i) + " is not finite (NaN or inf)";
    twice_area += a.x * b.y - b.x * a.y;
  }
  if (std::abs(twice_area) < 1e-9) return "the polygon has zero area";
  return "";
}

bool insidePolygon(const Polygon& poly, double x, double y) {
  bool in = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Point2D& a = poly[i];
    const Point2D& b = poly[j];
    if ((a.y > y) != (b.y > y) && x < a.x + (y - a.y) * (b.x - a.x) / (b.y - a.y)) in = !in;
  }
  return in;
}

double signedDistanceInside(const Polygon& poly, double x, double y) {
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const double ax = poly[j].x, ay = poly[j].y, ex = poly[i].x - ax, ey = poly[i].y - ay;
    const double len2 = ex * ex + ey * ey;
    const double t = len2 > 0.0 ? std::clamp(((x - ax) * ex + (y - ay) * ey) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, std::hypot(x - ax - t * ex, y - ay - t * ey));
  }
  return insidePolygon(poly, x, y) ? best : -best;
}

bool KeepOutLayer::setArea(const Polygon& area, std::string* why, double tolerance) {
  const std::string err = checkKeepOutArea(area);
  if (!err.empty()) {
    if (why) *why = err;
    return false;
  }
  bool same = area.size() == area_.size();
  for (size_t i = 0; same && i < area.size(); ++i)
    same = std::abs(area[i].x - area_[i].x) <= tolerance && std::abs(area[i].y - area_[i].y) <= tolerance;
  if (!same) {
    area_ = area;
    dirty_ = true;
  }
  return true;
}

void KeepOutLayer::clearArea() {
  if (area_.empty()) return;
  area_.clear();
  dirty_ = true;
}

void KeepOutLayer::matchSize(const Costmap2D&) {
  outside_.clear();
  if (active()) dirty_ = true;
}

void KeepOutLayer::rasterize(const Costmap2D& m) {
  const int nx = m.sizeX(), ny = m.sizeY();
  outside_.assign(static_cast<size_t>(nx) * ny, 1);
  const double res = m.resolution(), ox = m.originX(), oy = m.originY();
  for (int y = 0; y < ny; ++y) {
    const double wy = oy + (y + 0.5) * res;
    crossings_.clear();
    for (size_t i = 0, j = area_.size() - 1; i < area_.size(); j = i++) {
      const Point2D& a = area_[i];
      const Point2D& b = area_[j];
      if ((a.y > wy) != (b.y > wy)) crossings_.push_back(a.x + (wy - a.y) * (b.x - a.x) / (b.y - a.y));
    }
    std::sort(crossings_.begin(), crossings_.end());
    uint8_t* row = outside_.data() + static_cast<size_t>(y) * nx;
    for (size_t k = 0; k + 1 < crossings_.size(); k += 2) {
      // Cells whose centre x satisfies crossings[k] <= x < crossings[k+1] (insidePolygon's rule:
      // a centre exactly on a left edge is inside, on a right edge outside).
      const double first = std::ceil((crossings_[k] - ox) / res - 0.5);
      const double last = std::ceil((crossings_[k + 1] - ox) / res - 0.5);
      const int x0 = static_cast<int>(std::max(0.0, first));
      const int x1 = static_cast<int>(std::min(static_cast<double>(nx), last));
      if (x0 < x1) std::fill(row + x0, row + x1, 0);
    }
  }
}

void KeepOutLayer::updateBounds(const Costmap2D& master, CellBounds& bounds) {
  const size_t cells = static_cast<size_t>(master.sizeX()) * master.sizeY();
  if (active() && outside_.size() != cells) dirty_ = true;
  if (!dirty_) return;
  if (active()) rasterize(master);
  else outside_.clear();
  bounds.merge(master.fullBounds());
  dirty_ = false;
}

void KeepOutLayer::updateCosts(Costmap2D& master, const CellBounds& b) {
  if (!active() || outside_.empty()) return;
  const int nx = master.sizeX();
  for (int y = b.y0; y < b.y1; ++y) {
    const uint8_t* out = outside_.data() + static_cast<size_t>(y) * nx;
    uint8_t* row = master.data().data() + static_cast<size_t>(y) * nx;
    for (int x = b.x0; x < b.x1; ++x)
      if (out[x]) row[x] = kLethal;
  }
}

}  // namespace nav
}  // namespace coverage_nav
