// The discrete search of the scan matcher: every yaw of the window is tried; for each, the
// x/y translations are searched coarse to fine, a block of 2^h x 2^h translations being
// scored on the level-h pooled grid (an upper bound of every translation in it), so whole
// blocks that cannot beat the best full-resolution score so far are never looked into.
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "coverage_nav/slam/scan_matcher.hpp"

namespace coverage_nav {
namespace slam {

namespace {

struct Candidate {
  int angle = 0;     // index into the yaw list
  int x = 0, y = 0;  // translation in cells from the prior
  int64_t score = 0; // summed quantised grid values
};

// The scan's cells at each yaw, before any translation.
struct RotatedScans {
  std::vector<double> yaws;
  std::vector<std::vector<int>> cx, cy;
};

double angleStep(const std::vector<Point2>& points, double resolution, const SearchWindow& w) {
  double reach = 0.0;
  for (const Point2& p : points) reach = std::max(reach, std::hypot(p.x, p.y));
  // A yaw step that moves the farthest point by about one cell (Hess et al. 2016, eq. 7).
  double step = reach > resolution
                    ? std::acos(1.0 - resolution * resolution / (2.0 * reach * reach))
                    : w.angle_step_max;
  return std::clamp(step, w.angle_step_min, std::max(w.angle_step_min, w.angle_step_max));
}

RotatedScans rotateScans(const LikelihoodGrid& grid, const std::vector<Point2>& points,
                         const Pose2D& prior, const SearchWindow& window) {
  RotatedScans r;
  const double step = angleStep(points, grid.resolution(), window);
  const int n = static_cast<int>(std::ceil(window.angular / step - 1e-9));
  for (int k = -n; k <= n; ++k) {
    const double yaw = normalizeAngle(prior.yaw + k * step);
    const Pose2D at{prior.x, prior.y, yaw};
    std::vector<int> xs, ys;
    xs.reserve(points.size());
    ys.reserve(points.size());
    for (const Point2& p : points) {
      const Point2 q = transformPoint(at, p);
      xs.push_back(grid.cellX(q.x));
      ys.push_back(grid.cellY(q.y));
    }
    r.yaws.push_back(yaw);
    r.cx.push_back(std::move(xs));
    r.cy.push_back(std::move(ys));
  }
  return r;
}

class Search {
 public:
  Search(const PrecomputedGrids& pooled, const RotatedScans& scans, int window_cells)
      : pooled_(pooled), scans_(scans), w_(window_cells) {}

  int64_t score(int level, const Candidate& c) const {
    const std::vector<int>& xs = scans_.cx[c.angle];
    const std::vector<int>& ys = scans_.cy[c.angle];
    int64_t s = 0;
    for (size_t i = 0; i < xs.size(); ++i) s += pooled_.at(level, xs[i] + c.x, ys[i] + c.y);
    return s;
  }

  // Depth-first, best child first; `best` is raised by each full-resolution candidate.
  void descend(Candidate* candidates, size_t n, int level, Candidate& best) const {
    std::sort(candidates, candidates + n,
              [](const Candidate& a, const Candidate& b) { return a.score > b.score; });
    for (size_t i = 0; i < n; ++i) {
      const Candidate& c = candidates[i];
      if (c.score <= best.score) return;  // sorted: nothing after this one can win either
      if (level == 0) {
        best = c;
        continue;
      }
      const int s = 1 << (level - 1);
      Candidate children[4];
      size_t count = 0;
      for (int dy = 0; dy <= s; dy += s)
        for (int dx = 0; dx <= s; dx += s) {
          Candidate child{c.angle, c.x + dx, c.y + dy, 0};
          if (child.x > w_ || child.y > w_) continue;  // the block starts past the window
          child.score = score(level - 1, child);
          children[count++] = child;
        }
      descend(children, count, level - 1, best);
    }
  }

 private:
  const PrecomputedGrids& pooled_;
  const RotatedScans& scans_;
  int w_;
};

}  // namespace

DiscreteMatch branchAndBound(const LikelihoodGrid& grid, const PrecomputedGrids& pooled,
                             const std::vector<Point2>& points, const Pose2D& prior,
                             const SearchWindow& window, double min_score) {
  DiscreteMatch out;
  if (points.empty() || grid.empty()) return out;
  const RotatedScans scans = rotateScans(grid, points, prior, window);
  const int w = static_cast<int>(std::ceil(window.linear / grid.resolution() - 1e-9));
  // The coarsest level whose blocks still cover the window in a handful of pieces.
  int top = 0;
  while (top < pooled.depth() && (1 << top) < 2 * w + 1) ++top;
  const Search search(pooled, scans, w);
  std::vector<Candidate> roots;
  for (size_t a = 0; a < scans.yaws.size(); ++a)
    for (int y = -w; y <= w; y += 1 << top)
      for (int x = -w; x <= w; x += 1 << top) {
        Candidate c{static_cast<int>(a), x, y, 0};
        c.score = search.score(top, c);
        roots.push_back(c);
      }
  const double n = static_cast<double>(points.size());
  Candidate best;
  best.score = static_cast<int64_t>(std::floor(std::max(min_score, 0.0) * 255.0 * n)) - 1;
  const int64_t threshold = best.score;
  search.descend(roots.data(), roots.size(), top, best);
  if (best.score <= threshold) return out;
  out.found = true;
  out.pose = {prior.x + best.x * grid.resolution(), prior.y + best.y * grid.resolution(),
              scans.yaws[best.angle]};
  out.score = static_cast<double>(best.score) / (255.0 * n);
  return out;
}

}  // namespace slam
}  // namespace coverage_nav
