#include "coverage_nav/localizer/map/likelihood_field.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace coverage_nav {
namespace localizer {

int GridGeometry::cellX(double x) const {
  return static_cast<int>(std::floor((x - origin_x) / resolution));
}

int GridGeometry::cellY(double y) const {
  return static_cast<int>(std::floor((y - origin_y) / resolution));
}

namespace {

constexpr double kInf = 1e20;

// One pass of the 1-D transform: the lower envelope of the parabolas (q - p)^2 + f[p].
// `f` and `out` are strided views into the grid, so rows and columns share the code.
// Empty cells hold kInf; their parabolas never reach the envelope of a line with a seed.
void transform1d(const double* f, double* out, int n, int stride, std::vector<int>& v,
                 std::vector<double>& z) {
  int k = 0;
  v[0] = 0;
  z[0] = -kInf;
  z[1] = kInf;
  for (int q = 1; q < n; ++q) {
    const double fq = f[q * stride] + double(q) * q;
    double s = (fq - (f[v[k] * stride] + double(v[k]) * v[k])) / (2.0 * (q - v[k]));
    while (s <= z[k]) {  // ends at k == 0 at the latest, since z[0] = -kInf
      --k;
      s = (fq - (f[v[k] * stride] + double(v[k]) * v[k])) / (2.0 * (q - v[k]));
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = kInf;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const double d = q - v[k];
    out[q * stride] = d * d + f[v[k] * stride];
  }
}

}  // namespace

std::vector<double> squaredDistanceTransform(const std::vector<uint8_t>& seeds, int width,
                                             int height) {
  std::vector<double> grid(seeds.size());
  for (size_t i = 0; i < seeds.size(); ++i) grid[i] = seeds[i] ? 0.0 : kInf;
  std::vector<double> tmp(grid.size());
  const int n = std::max(width, height);
  std::vector<int> v(n);
  std::vector<double> z(n + 1);
  for (int x = 0; x < width; ++x) transform1d(&grid[x], &tmp[x], height, width, v, z);
  for (int y = 0; y < height; ++y)
    transform1d(&tmp[y * width], &grid[y * width], width, 1, v, z);
  return grid;
}

LikelihoodField::LikelihoodField(const GridGeometry& geometry,
                                 const std::vector<int8_t>& occupancy, double max_dist)
    : geometry_(geometry), max_dist_(max_dist) {
  const size_t n = static_cast<size_t>(geometry.width) * geometry.height;
  if (occupancy.size() != n) throw std::invalid_argument("occupancy size != width*height");
  if (!(geometry.resolution > 0.0)) throw std::invalid_argument("resolution must be > 0");
  std::vector<uint8_t>& occupied = occupied_;
  occupied.resize(n);
  free_.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const int v = occupancy[i];
    occupied[i] = v >= kOccupiedAtLeast;
    free_[i] = v >= 0 && v <= kFreeAtMost;
    if (free_[i]) free_cells_.push_back(static_cast<int>(i));
  }
  const std::vector<double> sq = squaredDistanceTransform(occupied, geometry.width,
                                                          geometry.height);
  distance_.resize(n);
  for (size_t i = 0; i < n; ++i)
    distance_[i] = static_cast<float>(std::min(std::sqrt(sq[i]) * geometry.resolution, max_dist));
}

double LikelihoodField::cellDistance(int ix, int iy) const {
  if (!geometry_.contains(ix, iy)) return max_dist_;
  return distance_[geometry_.index(ix, iy)];
}

double LikelihoodField::distance(double x, double y) const {
  return cellDistance(geometry_.cellX(x), geometry_.cellY(y));
}

bool LikelihoodField::isFree(double x, double y) const {
  const int ix = geometry_.cellX(x), iy = geometry_.cellY(y);
  return geometry_.contains(ix, iy) && free_[geometry_.index(ix, iy)];
}

bool LikelihoodField::isOccupied(double x, double y) const {
  const int ix = geometry_.cellX(x), iy = geometry_.cellY(y);
  return geometry_.contains(ix, iy) && occupied_[geometry_.index(ix, iy)];
}

}  // namespace localizer
}  // namespace coverage_nav
