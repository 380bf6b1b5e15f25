// Inflation layer: each cell takes the cost of its nearest lethal cell (Euclidean distance
// between cell centres), found by an exact distance transform over the update bounds padded
// by the inflation radius, then looked up in a table indexed by the squared cell distance.
//
// Distance transform: Felzenszwalb & Huttenlocher, "Distance Transforms of Sampled
// Functions" (Theory of Computing 8, 2012): a vertical pass gives each cell its distance
// to the nearest lethal cell of its column; a horizontal pass takes, per row, the lower
// envelope of the parabolas (x - q)^2 + g(q)^2. O(cells), independent of the radius.
#include <algorithm>
#include <cmath>
#include <limits>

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

void InflationLayer::buildTable(double res) {
  table_resolution_ = res;
  radius_cells_ = static_cast<int>(std::ceil(params_.inflation_radius / res));
  // Past radius_cells_ * res >= inflation_radius every cost is 0: the table stops there.
  const int max_d2 = radius_cells_ * radius_cells_;
  cost_by_d2_.assign(max_d2 + 1, kFreeSpace);
  for (int d2 = 0; d2 <= max_d2; ++d2) cost_by_d2_[d2] = costAt(std::sqrt(static_cast<double>(d2)) * res);
}

void InflationLayer::matchSize(const Costmap2D& master) {
  if (master.resolution() != table_resolution_) buildTable(master.resolution());
  dirty_all_ = true;
}

void InflationLayer::updateBounds(const Costmap2D& master, CellBounds& bounds) {
  if (master.resolution() != table_resolution_) buildTable(master.resolution());
  if (dirty_all_) bounds.merge(master.fullBounds());
  dirty_all_ = false;
}

void InflationLayer::distanceTransform(const Costmap2D& m, const CellBounds& b) {
  // Lethal cells up to one radius outside the bounds still inflate into them; farther ones
  // cannot reach a cell of `b` with a cost above 0.
  const CellBounds w = b.padded(radius_cells_, m.sizeX(), m.sizeY());
  const int ww = w.x1 - w.x0, bw = b.x1 - b.x0, bh = b.y1 - b.y0;
  // Column distances beyond the radius never give a cost: capped at cap (= "none").
  const int cap = radius_cells_ + 1;
  const uint16_t ucap = static_cast<uint16_t>(std::min(cap, 65535));
  up_.assign(ww, ucap);
  down_.assign(ww, ucap);
  column_.resize(static_cast<size_t>(ww) * bh);
  const uint8_t* data = m.data().data();
  const int nx = m.sizeX();
  // 1. Vertical pass, downwards then upwards, row by row (cache friendly).
  for (int y = w.y0; y < w.y1; ++y) {
    const uint8_t* row = data + static_cast<size_t>(y) * nx + w.x0;
    for (int i = 0; i < ww; ++i) up_[i] = row[i] == kLethal ? 0 : std::min<uint16_t>(up_[i] + 1, ucap);
    if (y >= b.y0 && y < b.y1) std::copy(up_.begin(), up_.end(), column_.begin() + static_cast<size_t>(y - b.y0) * ww);
  }
  for (int y = w.y1 - 1; y >= w.y0; --y) {
    const uint8_t* row = data + static_cast<size_t>(y) * nx + w.x0;
    for (int i = 0; i < ww; ++i) down_[i] = row[i] == kLethal ? 0 : std::min<uint16_t>(down_[i] + 1, ucap);
    if (y >= b.y0 && y < b.y1) {
      uint16_t* col = column_.data() + static_cast<size_t>(y - b.y0) * ww;
      for (int i = 0; i < ww; ++i) col[i] = std::min(col[i], down_[i]);
    }
  }
  // 2. Horizontal pass: lower envelope of the parabolas of the columns that have a lethal
  // cell within the radius (sites_), evaluated at the cells of `b`.
  constexpr int kNone = std::numeric_limits<int>::max();
  dist2_.assign(static_cast<size_t>(bw) * bh, kNone);
  sites_.resize(ww);
  breaks_.resize(ww + 1);
  const int bx0 = b.x0 - w.x0;  // first output column, window coordinates
  for (int r = 0; r < bh; ++r) {
    const uint16_t* g = column_.data() + static_cast<size_t>(r) * ww;
    const auto f = [&](int q) { return static_cast<double>(g[q]) * g[q] + static_cast<double>(q) * q; };
    int k = -1;
    for (int q = 0; q < ww; ++q) {
      if (g[q] >= cap) continue;
      if (k < 0) {
        k = 0;
        sites_[0] = q;
        breaks_[0] = -std::numeric_limits<double>::infinity();
        breaks_[1] = std::numeric_limits<double>::infinity();
        continue;
      }
      double s = (f(q) - f(sites_[k])) / (2.0 * (q - sites_[k]));
      while (k > 0 && s <= breaks_[k]) {
        --k;
        s = (f(q) - f(sites_[k])) / (2.0 * (q - sites_[k]));
      }
      ++k;
      sites_[k] = q;
      breaks_[k] = s;
      breaks_[k + 1] = std::numeric_limits<double>::infinity();
    }
    if (k < 0) continue;  // no lethal cell near this row
    int* out = dist2_.data() + static_cast<size_t>(r) * bw;
    int j = 0;
    for (int i = 0; i < bw; ++i) {
      const int x = bx0 + i;
      while (breaks_[j + 1] < x) ++j;
      const int dx = x - sites_[j];
      out[i] = dx * dx + g[sites_[j]] * g[sites_[j]];
    }
  }
}

void InflationLayer::updateCosts(Costmap2D& m, const CellBounds& b) {
  if (b.empty() || radius_cells_ == 0) return;
  distanceTransform(m, b);
  // An unknown cell only takes a cost that makes it untraversable anyway (costmap_2d).
  const uint8_t unknown_floor = params_.inflate_unknown ? kFreeSpace + 1 : kInscribed;
  const int max_d2 = static_cast<int>(cost_by_d2_.size()) - 1;
  const int bw = b.x1 - b.x0;
  for (int y = b.y0; y < b.y1; ++y) {
    const int* d2 = dist2_.data() + static_cast<size_t>(y - b.y0) * bw;
    uint8_t* row = m.data().data() + m.index(b.x0, y);
    for (int i = 0; i < bw; ++i) {
      if (d2[i] > max_d2) continue;
      const uint8_t c = cost_by_d2_[d2[i]];
      uint8_t& cell = row[i];
      if (cell == kNoInformation) {
        if (c >= unknown_floor) cell = c;
      } else if (cell < c) {
        cell = c;
      }
    }
  }
}

}  // namespace nav
}  // namespace coverage_nav
