// The reference side of correlative scan matching (Olson, "Real-Time Correlative Scan
// Matching", ICRA 2009): a raster in which each cell holds how likely a beam is to end
// there, exp(-d^2 / 2 sigma^2) of the distance d from the cell centre to the nearest
// reference point. Sigma ("smear") widens the basin the search sees. Each cell also
// remembers which reference point is nearest to it, and each point the line its
// neighbours lie on, so that the refinement can measure exact point-to-line distances.
#pragma once

#include <cstdint>
#include <vector>

#include "coverage_nav/slam/types.hpp"

namespace coverage_nav {
namespace slam {

class LikelihoodGrid {
 public:
  LikelihoodGrid() = default;

  /// Covers the points' bounding box grown by `margin` m (where query points may land), and
  /// `low_pad` extra empty cells on the low x and y sides (the pooled grids need them).
  LikelihoodGrid(const std::vector<Point2>& points, double resolution, double smear,
                 double margin, int low_pad = 0);
  /// The same, in place: the buffers of the last build are reused (no fresh pages to fault
  /// in for every keyframe).
  void build(const std::vector<Point2>& points, double resolution, double smear, double margin,
             int low_pad = 0);

  int width() const { return width_; }
  int height() const { return height_; }
  double resolution() const { return resolution_; }
  double originX() const { return origin_x_; }
  double originY() const { return origin_y_; }
  bool empty() const { return width_ == 0 || height_ == 0; }

  /// Cell holding x (floor), which may lie outside the grid.
  int cellX(double x) const;
  int cellY(double y) const;
  /// Value of a cell, 0 outside the grid.
  float cell(int ix, int iy) const {
    return ix >= 0 && iy >= 0 && ix < width_ && iy < height_ ? values_[iy * width_ + ix] : 0.0f;
  }
  /// Bilinear interpolation between cell centres, with the gradient (per m) if asked for.
  double interpolate(double x, double y, double* grad_x = nullptr, double* grad_y = nullptr) const;

  const std::vector<float>& values() const { return values_; }

  /// The reference point nearest to the centre of cell (ix, iy) within 3 sigma, or -1.
  int nearest(int ix, int iy) const {
    return ix >= 0 && iy >= 0 && ix < width_ && iy < height_ ? nearest_[iy * width_ + ix] : -1;
  }
  const std::vector<Point2>& points() const { return points_; }
  /// What the neighbourhood of point k looks like to the refinement.
  enum class Shape : uint8_t {
    kNone,   ///< too few neighbours (a stray or sparse far return): not matched against
    kLine,   ///< a line (a wall): match along its normal only
    kPoint,  ///< no line (a corner, a post): match to the point in both directions
  };
  Shape shape(int k) const { return shapes_[k]; }
  /// Unit normal of the line through point k's neighbourhood (kLine only).
  const Point2& normal(int k) const { return normals_[k]; }
  /// A point on that line: the neighbourhood's centroid, which averages the reference's
  /// range noise away (the point itself where there is no line).
  const Point2& anchor(int k) const { return anchors_[k]; }

 private:
  void bucketPoints();
  void splat(int k, int radius, const std::vector<float>& table, double table_step);
  void fitNormals();

  int width_ = 0, height_ = 0;
  double resolution_ = 0.05, origin_x_ = 0.0, origin_y_ = 0.0;
  std::vector<float> values_;
  std::vector<int> nearest_;
  std::vector<Point2> points_;
  std::vector<Point2> normals_;
  std::vector<Point2> anchors_;
  std::vector<Shape> shapes_;
  // Points by cell, and scratch space, kept between builds.
  std::vector<int> bucket_start_, bucket_order_, bucket_cell_, bucket_fill_;
  std::vector<uint8_t> bucket_used_;
};

/// The multi-resolution side of the search (branch and bound as in Hess et al., "Real-Time
/// Loop Closure in 2D LIDAR SLAM", 2016): level h holds, per cell, the maximum of the base
/// grid over the 2^h x 2^h block starting there, so the summed score of a block of
/// translations never exceeds its level-h score. Values are quantised to 0..255.
class PrecomputedGrids {
 public:
  PrecomputedGrids() = default;
  /// Levels 0..depth of `base`; `base` must have at least 2^depth cells of low-side padding.
  PrecomputedGrids(const LikelihoodGrid& base, int depth) { build(base, depth); }
  /// The same, in place, reusing the buffers of the last build.
  void build(const LikelihoodGrid& base, int depth);

  int depth() const { return static_cast<int>(levels_.size()) - 1; }
  uint8_t at(int level, int ix, int iy) const {
    return ix >= 0 && iy >= 0 && ix < width_ && iy < height_
               ? levels_[level][static_cast<size_t>(iy) * width_ + ix]
               : uint8_t{0};
  }

 private:
  int width_ = 0, height_ = 0;
  std::vector<std::vector<uint8_t>> levels_;
};

}  // namespace slam
}  // namespace coverage_nav
