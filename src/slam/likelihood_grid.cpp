#include "coverage_nav/slam/likelihood_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace coverage_nav {
namespace slam {

namespace {

// Bigger grids than this mean a bug upstream (points at absurd coordinates), not a map.
constexpr double kMaxCells = 64.0e6;
// The Gaussian is tabulated by squared distance in steps of this many cell^2.
constexpr double kTableStep = 1.0 / 64.0;

}  // namespace

LikelihoodGrid::LikelihoodGrid(const std::vector<Point2>& points, double resolution,
                               double smear, double margin, int low_pad) {
  build(points, resolution, smear, margin, low_pad);
}

void LikelihoodGrid::build(const std::vector<Point2>& points, double resolution, double smear,
                           double margin, int low_pad) {
  width_ = height_ = 0;
  resolution_ = resolution;
  points_.clear();
  if (points.empty() || !(resolution > 0.0)) return;
  double x0 = std::numeric_limits<double>::max(), y0 = x0, x1 = -x0, y1 = -x0;
  for (const Point2& p : points) {
    x0 = std::min(x0, p.x), y0 = std::min(y0, p.y);
    x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
  }
  const double pad = low_pad * resolution;
  origin_x_ = std::floor((x0 - margin) / resolution) * resolution - pad;
  origin_y_ = std::floor((y0 - margin) / resolution) * resolution - pad;
  const double w = std::ceil((x1 + margin - origin_x_) / resolution) + 1.0;
  const double h = std::ceil((y1 + margin - origin_y_) / resolution) + 1.0;
  if (!(w * h < kMaxCells)) return;
  width_ = static_cast<int>(w);
  height_ = static_cast<int>(h);
  values_.assign(static_cast<size_t>(width_) * height_, 0.0f);
  nearest_.assign(values_.size(), -1);
  points_ = points;
  bucketPoints();
  // Beyond 2.5 sigma the Gaussian is below 5 %: not worth the cells it would touch.
  const int radius = std::max(1, static_cast<int>(std::ceil(2.5 * smear / resolution)));
  const double inv = resolution * resolution / (2.0 * smear * smear);  // per cell^2
  std::vector<float> table(static_cast<size_t>(2 * (radius + 1) * (radius + 1) / kTableStep) + 2);
  for (size_t k = 0; k < table.size(); ++k)
    table[k] = static_cast<float>(std::exp(-static_cast<double>(k) * kTableStep * inv));
  // Overlapping keyframes see each wall many times over: one point per cell (the one nearest
  // its centre) carries the cell into the smoothed grid; the line fits still use them all.
  for (size_t c = 0; c + 1 < bucket_start_.size(); ++c) {
    if (bucket_start_[c] == bucket_start_[c + 1]) continue;  // most cells: no point at all
    int best = -1;
    double best_d2 = 0.0;
    const double cx = origin_x_ + (static_cast<double>(c % width_) + 0.5) * resolution_;
    const double cy = origin_y_ + (static_cast<double>(c / width_) + 0.5) * resolution_;
    for (int i = bucket_start_[c]; i < bucket_start_[c + 1]; ++i) {
      const Point2& p = points_[bucket_order_[i]];
      const double d2 = (p.x - cx) * (p.x - cx) + (p.y - cy) * (p.y - cy);
      if (best < 0 || d2 < best_d2) best = bucket_order_[i], best_d2 = d2;
    }
    if (best >= 0) splat(best, radius, table, kTableStep);
  }
  fitNormals();
}

void LikelihoodGrid::bucketPoints() {
  // Counting sort of the points by cell: bucket c holds bucket_order_[start[c] .. start[c+1]).
  const size_t cells = static_cast<size_t>(width_) * height_;
  bucket_start_.assign(cells + 1, 0);
  bucket_order_.resize(points_.size());
  bucket_cell_.resize(points_.size());
  for (size_t k = 0; k < points_.size(); ++k) {
    bucket_cell_[k] = static_cast<int>(cellY(points_[k].y)) * width_ + cellX(points_[k].x);
    ++bucket_start_[bucket_cell_[k] + 1];
  }
  for (size_t c = 0; c < cells; ++c) bucket_start_[c + 1] += bucket_start_[c];
  bucket_fill_.assign(bucket_start_.begin(), bucket_start_.end() - 1);
  for (size_t k = 0; k < points_.size(); ++k)
    bucket_order_[bucket_fill_[bucket_cell_[k]]++] = static_cast<int>(k);
}

void LikelihoodGrid::splat(int k, int radius, const std::vector<float>& table,
                           double table_step) {
  // The exact point (not its cell) sets the distances: sub-cell precision for the refinement.
  const Point2& p = points_[k];
  const double gx = (p.x - origin_x_) / resolution_ - 0.5, gy = (p.y - origin_y_) / resolution_ - 0.5;
  const int cx = static_cast<int>(std::lround(gx)), cy = static_cast<int>(std::lround(gy));
  for (int iy = std::max(0, cy - radius); iy <= std::min(height_ - 1, cy + radius); ++iy) {
    const double dy = iy - gy;
    const size_t row = static_cast<size_t>(iy) * width_;
    for (int ix = std::max(0, cx - radius); ix <= std::min(width_ - 1, cx + radius); ++ix) {
      const double dx = ix - gx;
      const size_t t = static_cast<size_t>((dx * dx + dy * dy) / table_step + 0.5);
      if (t < table.size() && table[t] > values_[row + ix]) {
        values_[row + ix] = table[t];  // the nearest point so far is also the likeliest
        nearest_[row + ix] = k;
      }
    }
  }
}

void LikelihoodGrid::fitNormals() {
  // Lines are fitted to every reference point near a cell's nearest point, not to the
  // nearest points themselves: those are picked from the free side of a noisy wall, and
  // their centroid would sit a noise sigma in front of it.
  constexpr int kReach = 2;            // cells searched round a point
  constexpr double kRadius = 2.5;      // cells: neighbours within this distance
  constexpr double kMinNeighbours = 4; // fewer (the point included): no shape to speak of
  constexpr double kLineRatio = 0.25;  // smallest / largest spread below this: a line
  normals_.assign(points_.size(), Point2{0.0, 0.0});
  anchors_ = points_;
  shapes_.assign(points_.size(), Shape::kNone);
  std::vector<uint8_t>& used = bucket_used_;
  used.assign(points_.size(), 0);
  for (int k : nearest_)
    if (k >= 0) used[k] = 1;
  const double r2 = kRadius * kRadius * resolution_ * resolution_;
  for (size_t k = 0; k < points_.size(); ++k) {
    if (!used[k]) continue;  // no cell refers to it: the refinement never asks
    const Point2& p = points_[k];
    const int cx = cellX(p.x), cy = cellY(p.y);
    double n = 0.0, mx = 0.0, my = 0.0, sxx = 0.0, sxy = 0.0, syy = 0.0;
    for (int iy = std::max(0, cy - kReach); iy <= std::min(height_ - 1, cy + kReach); ++iy)
      for (int ix = std::max(0, cx - kReach); ix <= std::min(width_ - 1, cx + kReach); ++ix) {
        const size_t c = static_cast<size_t>(iy) * width_ + ix;
        for (int i = bucket_start_[c]; i < bucket_start_[c + 1]; ++i) {
          const Point2& q = points_[bucket_order_[i]];
          const double dx = q.x - p.x, dy = q.y - p.y;
          if (dx * dx + dy * dy > r2) continue;
          // Running sums about p (not the origin) keep the spreads well conditioned.
          n += 1.0, mx += dx, my += dy, sxx += dx * dx, sxy += dx * dy, syy += dy * dy;
        }
      }
    if (n < kMinNeighbours) continue;
    shapes_[k] = Shape::kPoint;
    mx /= n, my /= n;
    sxx = sxx / n - mx * mx, sxy = sxy / n - mx * my, syy = syy / n - my * my;
    const double mean = 0.5 * (sxx + syy), diff = 0.5 * (sxx - syy);
    const double spread = std::sqrt(diff * diff + sxy * sxy);
    const double small = mean - spread, large = mean + spread;
    if (!(large > 0.0) || small > kLineRatio * large) continue;
    // Eigenvector of the smaller eigenvalue: the line's normal.
    const double angle = 0.5 * std::atan2(2.0 * sxy, sxx - syy) + 0.5 * M_PI;
    normals_[k] = {std::cos(angle), std::sin(angle)};
    anchors_[k] = {p.x + mx, p.y + my};
    shapes_[k] = Shape::kLine;
  }
}

int LikelihoodGrid::cellX(double x) const {
  return static_cast<int>(std::floor((x - origin_x_) / resolution_));
}

int LikelihoodGrid::cellY(double y) const {
  return static_cast<int>(std::floor((y - origin_y_) / resolution_));
}

double LikelihoodGrid::interpolate(double x, double y, double* grad_x, double* grad_y) const {
  const double gx = (x - origin_x_) / resolution_ - 0.5, gy = (y - origin_y_) / resolution_ - 0.5;
  const double fx0 = std::floor(gx), fy0 = std::floor(gy);
  const int ix = static_cast<int>(fx0), iy = static_cast<int>(fy0);
  const double fx = gx - fx0, fy = gy - fy0;
  const double v00 = cell(ix, iy), v10 = cell(ix + 1, iy);
  const double v01 = cell(ix, iy + 1), v11 = cell(ix + 1, iy + 1);
  if (grad_x) *grad_x = ((1.0 - fy) * (v10 - v00) + fy * (v11 - v01)) / resolution_;
  if (grad_y) *grad_y = ((1.0 - fx) * (v01 - v00) + fx * (v11 - v10)) / resolution_;
  return (1.0 - fy) * ((1.0 - fx) * v00 + fx * v10) + fy * ((1.0 - fx) * v01 + fx * v11);
}

void PrecomputedGrids::build(const LikelihoodGrid& base, int depth) {
  width_ = base.width();
  height_ = base.height();
  const size_t n = static_cast<size_t>(width_) * height_;
  levels_.resize(static_cast<size_t>(std::max(depth, 0)) + 1);
  for (std::vector<uint8_t>& level : levels_) level.resize(n);  // every cell is written below
  for (size_t i = 0; i < n; ++i)
    levels_[0][i] = static_cast<uint8_t>(std::lround(255.0f * base.values()[i]));
  // Level h from level h-1: a 2s block is four s blocks (s = 2^(h-1)); past the grid is 0.
  for (int h = 1; h <= depth; ++h) {
    const int s = 1 << (h - 1);
    const std::vector<uint8_t>& prev = levels_[h - 1];
    std::vector<uint8_t>& cur = levels_[h];
    for (int iy = 0; iy < height_; ++iy) {
      const bool up = iy + s < height_;
      const uint8_t* r0 = &prev[static_cast<size_t>(iy) * width_];
      const uint8_t* r1 = up ? &prev[static_cast<size_t>(iy + s) * width_] : nullptr;
      uint8_t* out = &cur[static_cast<size_t>(iy) * width_];
      for (int ix = 0; ix < width_; ++ix) {
        uint8_t m = r0[ix];
        if (ix + s < width_) m = std::max(m, r0[ix + s]);
        if (up) {
          m = std::max(m, r1[ix]);
          if (ix + s < width_) m = std::max(m, r1[ix + s]);
        }
        out[ix] = m;
      }
    }
  }
}

}  // namespace slam
}  // namespace coverage_nav
