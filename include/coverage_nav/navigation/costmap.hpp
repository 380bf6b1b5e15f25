// A 2-D cost grid with the costmap_2d cost scale (0 free .. 252 inflated, 253 inscribed,
// 254 lethal, 255 unknown), world <-> cell conversion and cell-level ray walking.
#pragma once

#include <cstdint>
#include <vector>

#include "coverage_nav/navigation/types.hpp"

namespace coverage_nav {
namespace nav {

constexpr uint8_t kFreeSpace = 0;
constexpr uint8_t kInscribed = 253;
constexpr uint8_t kLethal = 254;
constexpr uint8_t kNoInformation = 255;

/** Cell rectangle [x0, x1) x [y0, y1); empty when x0 >= x1 or y0 >= y1. */
struct CellBounds {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool empty() const { return x0 >= x1 || y0 >= y1; }
  void expand(int x, int y);             // grows to contain cell (x, y)
  void merge(const CellBounds& other);
  CellBounds padded(int cells, int nx, int ny) const;  // grown and clipped to the grid
};

class Costmap2D {
 public:
  Costmap2D() = default;
  Costmap2D(int nx, int ny, double resolution, double origin_x, double origin_y,
            uint8_t fill = kFreeSpace);

  /** Reallocates; every cell takes `fill`. */
  void resize(int nx, int ny, double resolution, double origin_x, double origin_y,
              uint8_t fill = kFreeSpace);
  /** Moves the origin (rolling window), keeping the cells that stay inside, filling the rest. */
  void shiftOrigin(double new_origin_x, double new_origin_y, uint8_t fill);
  void fill(uint8_t value);
  void fillBounds(const CellBounds& b, uint8_t value);

  int sizeX() const { return nx_; }
  int sizeY() const { return ny_; }
  double resolution() const { return resolution_; }
  double originX() const { return origin_x_; }
  double originY() const { return origin_y_; }
  double sizeXWorld() const { return nx_ * resolution_; }
  double sizeYWorld() const { return ny_ * resolution_; }

  bool inside(int mx, int my) const { return mx >= 0 && my >= 0 && mx < nx_ && my < ny_; }
  /** Cell containing the world point; false (cell still computed) when outside the grid. */
  bool worldToMap(double wx, double wy, int& mx, int& my) const;
  /** World coordinates of the cell centre. */
  void mapToWorld(int mx, int my, double& wx, double& wy) const;
  int index(int mx, int my) const { return my * nx_ + mx; }

  uint8_t cost(int mx, int my) const { return data_[index(mx, my)]; }
  void setCost(int mx, int my, uint8_t c) { data_[index(mx, my)] = c; }
  /** Cost at a world point; `outside` when it lies off the grid. */
  uint8_t worldCost(double wx, double wy, uint8_t outside = kNoInformation) const;

  std::vector<uint8_t>& data() { return data_; }
  const std::vector<uint8_t>& data() const { return data_; }
  CellBounds fullBounds() const { return {0, 0, nx_, ny_}; }

  /**
   * Highest cost on the polygon's outline (cells visited by Bresenham along each edge).
   * Off-grid cells count as kNoInformation.
   */
  uint8_t polygonOutlineCost(const Polygon& world_polygon) const;

 private:
  int nx_ = 0, ny_ = 0;
  double resolution_ = 0.05;
  double origin_x_ = 0.0, origin_y_ = 0.0;
  std::vector<uint8_t> data_;
};

/**
 * Walks the cells of the segment (x0, y0) -> (x1, y1) (Bresenham), calling f(x, y) for each;
 * stops early when f returns false. Endpoints included.
 */
template <typename F>
void walkLine(int x0, int y0, int x1, int y1, F&& f) {
  const int dx = x1 > x0 ? x1 - x0 : x0 - x1;
  const int dy = y1 > y0 ? y1 - y0 : y0 - y1;
  const int sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
  int err = dx - dy;
  while (true) {
    if (!f(x0, y0)) return;
    if (x0 == x1 && y0 == y1) return;
    const int e2 = 2 * err;
    if (e2 > -dy) { err -= dy; x0 += sx; }
    if (e2 < dx) { err += dx; y0 += sy; }
  }
}

/** OccupancyGrid value for a cost (costmap_2d's translation: 253 -> 99, 254 -> 100, 255 -> -1). */
int8_t costToOccupancy(uint8_t cost);

}  // namespace nav
}  // namespace coverage_nav
