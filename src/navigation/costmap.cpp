#include "coverage_nav/navigation/costmap.hpp"

#include <algorithm>
#include <cmath>

namespace coverage_nav {
namespace nav {

void CellBounds::expand(int x, int y) {
  if (empty()) {
    *this = {x, y, x + 1, y + 1};
    return;
  }
  x0 = std::min(x0, x);
  y0 = std::min(y0, y);
  x1 = std::max(x1, x + 1);
  y1 = std::max(y1, y + 1);
}

void CellBounds::merge(const CellBounds& o) {
  if (o.empty()) return;
  if (empty()) {
    *this = o;
    return;
  }
  x0 = std::min(x0, o.x0);
  y0 = std::min(y0, o.y0);
  x1 = std::max(x1, o.x1);
  y1 = std::max(y1, o.y1);
}

CellBounds CellBounds::padded(int cells, int nx, int ny) const {
  if (empty()) return *this;
  return {std::max(0, x0 - cells), std::max(0, y0 - cells), std::min(nx, x1 + cells),
          std::min(ny, y1 + cells)};
}

Costmap2D::Costmap2D(int nx, int ny, double resolution, double ox, double oy, uint8_t fill) {
  resize(nx, ny, resolution, ox, oy, fill);
}

void Costmap2D::resize(int nx, int ny, double resolution, double ox, double oy, uint8_t fill) {
  nx_ = std::max(0, nx);
  ny_ = std::max(0, ny);
  resolution_ = resolution;
  origin_x_ = ox;
  origin_y_ = oy;
  data_.assign(static_cast<size_t>(nx_) * ny_, fill);
}

void Costmap2D::shiftOrigin(double new_ox, double new_oy, uint8_t fill) {
  // Move by whole cells so that surviving cells keep their exact world position.
  const int dx = static_cast<int>(std::floor((new_ox - origin_x_) / resolution_ + 1e-6));
  const int dy = static_cast<int>(std::floor((new_oy - origin_y_) / resolution_ + 1e-6));
  if (dx == 0 && dy == 0) return;
  std::vector<uint8_t> moved(data_.size(), fill);
  for (int y = 0; y < ny_; ++y) {
    const int sy = y + dy;
    if (sy < 0 || sy >= ny_) continue;
    for (int x = 0; x < nx_; ++x) {
      const int sx = x + dx;
      if (sx >= 0 && sx < nx_) moved[index(x, y)] = data_[index(sx, sy)];
    }
  }
  data_.swap(moved);
  origin_x_ += dx * resolution_;
  origin_y_ += dy * resolution_;
}

void Costmap2D::fill(uint8_t value) { std::fill(data_.begin(), data_.end(), value); }

void Costmap2D::fillBounds(const CellBounds& b, uint8_t value) {
  for (int y = b.y0; y < b.y1; ++y)
    std::fill(data_.begin() + index(b.x0, y), data_.begin() + index(b.x1, y), value);
}

bool Costmap2D::worldToMap(double wx, double wy, int& mx, int& my) const {
  mx = static_cast<int>(std::floor((wx - origin_x_) / resolution_));
  my = static_cast<int>(std::floor((wy - origin_y_) / resolution_));
  return inside(mx, my);
}

void Costmap2D::mapToWorld(int mx, int my, double& wx, double& wy) const {
  wx = origin_x_ + (mx + 0.5) * resolution_;
  wy = origin_y_ + (my + 0.5) * resolution_;
}

uint8_t Costmap2D::worldCost(double wx, double wy, uint8_t outside) const {
  int mx, my;
  return worldToMap(wx, wy, mx, my) ? cost(mx, my) : outside;
}

uint8_t Costmap2D::polygonOutlineCost(const Polygon& poly) const {
  uint8_t worst = 0;
  const size_t n = poly.size();
  for (size_t i = 0; i < n && worst < kLethal; ++i) {
    int x0, y0, x1, y1;
    const bool in0 = worldToMap(poly[i].x, poly[i].y, x0, y0);
    const bool in1 = worldToMap(poly[(i + 1) % n].x, poly[(i + 1) % n].y, x1, y1);
    if (!in0 || !in1) return kNoInformation;
    walkLine(x0, y0, x1, y1, [&](int x, int y) {
      worst = std::max(worst, cost(x, y));
      return worst < kLethal;
    });
  }
  return worst;
}

int8_t costToOccupancy(uint8_t cost) {
  if (cost == kNoInformation) return -1;
  if (cost == kLethal) return 100;
  if (cost == kInscribed) return 99;
  if (cost == kFreeSpace) return 0;
  return static_cast<int8_t>(1 + (97 * (cost - 1)) / 251);  // 1..252 -> 1..98
}

}  // namespace nav
}  // namespace coverage_nav
