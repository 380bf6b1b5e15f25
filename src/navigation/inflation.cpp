// Inflation layer: every lethal cell stamps a precomputed distance kernel (max-combined),
// which gives each cell the cost of its nearest lethal cell exactly (Euclidean, cell centres).
#include <cmath>

#include "coverage_nav/navigation/layers.hpp"

namespace coverage_nav {
namespace nav {

uint8_t InflationLayer::costAt(double d) const {
  if (d <= 0.0) return kLethal;
  if (d <= params_.inscribed_radius) return kInscribed;
  if (d > params_.inflation_radius) return kFreeSpace;
  const double factor = std::exp(-params_.cost_scaling_factor * (d - params_.inscribed_radius));
  return static_cast<uint8_t>((kInscribed - 1) * factor);
}

void InflationLayer::buildKernel(double res) {
  kernel_.clear();
  kernel_resolution_ = res;
  radius_cells_ = static_cast<int>(std::ceil(params_.inflation_radius / res));
  for (int dy = -radius_cells_; dy <= radius_cells_; ++dy) {
    for (int dx = -radius_cells_; dx <= radius_cells_; ++dx) {
      if (dx == 0 && dy == 0) continue;
      const uint8_t c = costAt(std::hypot(dx, dy) * res);
      if (c > kFreeSpace) kernel_.push_back({dx, dy, c});
    }
  }
}

void InflationLayer::matchSize(const Costmap2D& master) {
  if (master.resolution() != kernel_resolution_) buildKernel(master.resolution());
  dirty_all_ = true;
}

void InflationLayer::updateBounds(const Costmap2D& master, CellBounds& bounds) {
  if (master.resolution() != kernel_resolution_) buildKernel(master.resolution());
  if (dirty_all_) bounds.merge(master.fullBounds());
  dirty_all_ = false;
}

void InflationLayer::stamp(Costmap2D& m, int sx, int sy, const CellBounds& b) const {
  const uint8_t unknown_floor = params_.inflate_unknown ? kFreeSpace + 1 : kInscribed;
  for (const auto& k : kernel_) {
    const int x = sx + k.dx, y = sy + k.dy;
    if (x < b.x0 || y < b.y0 || x >= b.x1 || y >= b.y1) continue;
    uint8_t& cell = m.data()[m.index(x, y)];
    if (cell == kNoInformation) {
      // An unknown cell only takes a cost that makes it untraversable anyway (costmap_2d).
      if (k.cost >= unknown_floor) cell = k.cost;
    } else if (cell < k.cost) {
      cell = k.cost;
    }
  }
}

void InflationLayer::updateCosts(Costmap2D& m, const CellBounds& b) {
  if (b.empty() || kernel_.empty()) return;
  // Lethal cells up to one radius outside the bounds still inflate into them.
  const CellBounds src = b.padded(radius_cells_, m.sizeX(), m.sizeY());
  const auto lethal = [&](int x, int y) { return !m.inside(x, y) || m.cost(x, y) == kLethal; };
  for (int y = src.y0; y < src.y1; ++y) {
    for (int x = src.x0; x < src.x1; ++x) {
      if (m.cost(x, y) != kLethal) continue;
      // A cell walled in by lethal cells is never the nearest obstacle of a free cell.
      if (lethal(x - 1, y) && lethal(x + 1, y) && lethal(x, y - 1) && lethal(x, y + 1) &&
          m.inside(x - 1, y) && m.inside(x + 1, y) && m.inside(x, y - 1) && m.inside(x, y + 1))
        continue;
      stamp(m, x, y, b);
    }
  }
}

}  // namespace nav
}  // namespace coverage_nav
