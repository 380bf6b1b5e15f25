// Path extraction for NavfnPlanner: gradient descent on the potential, half a cell per
// step, with a fall-back to the cheapest 8-neighbour where the gradient gives no progress
// (saddles, plateaus, cells next to obstacles).
#include <cmath>
#include <limits>

#include "coverage_nav/navigation/navfn.hpp"

namespace coverage_nav {
namespace nav {
namespace {
constexpr float kInf = std::numeric_limits<float>::infinity();
}

void NavfnPlanner::gradientAt(int i, double& gx, double& gy) const {
  const int x = i % nx_, y = i / nx_;
  const float p = pot_[i];
  // An unreached or blocked neighbour counts as a high wall, so the path is pushed away.
  const float wall = p + static_cast<float>(params_.neutral_cost * 4.0);
  const auto at = [&](int xx, int yy) {
    if (xx < 0 || yy < 0 || xx >= nx_ || yy >= ny_) return wall;
    const float v = pot_[yy * nx_ + xx];
    return v == kInf ? wall : v;
  };
  gx = 0.5 * (at(x + 1, y) - at(x - 1, y));
  gy = 0.5 * (at(x, y + 1) - at(x, y - 1));
  const double n = std::hypot(gx, gy);
  if (n > 0.0) gx /= n, gy /= n;
}

bool NavfnPlanner::extractPath(const Costmap2D& cm, int sx, int sy, int gx, int gy,
                               Path2D& plan) const {
  // Position in cell units: cell (i, j) covers [i, i + 1) x [j, j + 1).
  double px = sx + 0.5, py = sy + 0.5;
  std::vector<Point2D> pts{{px, py}};
  const size_t max_steps = 8 * static_cast<size_t>(nx_ + ny_) + 4 * (std::abs(sx - gx) + std::abs(sy - gy)) * 4;
  int cx = sx, cy = sy, same_cell = 0;
  for (size_t step = 0; step < max_steps; ++step) {
    if (std::hypot(px - (gx + 0.5), py - (gy + 0.5)) <= 1.0) {
      pts.push_back({gx + 0.5, gy + 0.5});
      break;
    }
    double dx, dy;
    gradientAt(cy * nx_ + cx, dx, dy);
    const double nx = px - 0.5 * dx, ny = py - 0.5 * dy;
    const int ncx = static_cast<int>(std::floor(nx)), ncy = static_cast<int>(std::floor(ny));
    const bool inside = ncx >= 0 && ncy >= 0 && ncx < nx_ && ncy < ny_;
    const bool descends = inside && pot_[ncy * nx_ + ncx] <= pot_[cy * nx_ + cx];
    if (descends && (dx != 0.0 || dy != 0.0) && same_cell < 3) {
      same_cell = (ncx == cx && ncy == cy) ? same_cell + 1 : 0;
      px = nx, py = ny, cx = ncx, cy = ncy;
    } else {
      // Discrete step to the lowest of the 8 neighbours (strictly lower: always ends).
      int best = -1;
      float best_p = pot_[cy * nx_ + cx];
      for (int oy = -1; oy <= 1; ++oy)
        for (int ox = -1; ox <= 1; ++ox) {
          const int x = cx + ox, y = cy + oy;
          if ((ox || oy) && x >= 0 && y >= 0 && x < nx_ && y < ny_ && pot_[y * nx_ + x] < best_p)
            best = y * nx_ + x, best_p = pot_[best];
        }
      if (best < 0) return false;
      cx = best % nx_, cy = best / nx_, px = cx + 0.5, py = cy + 0.5;
      same_cell = 0;
    }
    pts.push_back({px, py});
    if (step + 1 == max_steps) return false;
  }
  plan.clear();
  const double res = cm.resolution();
  for (size_t k = 0; k < pts.size(); ++k) {
    const size_t n = k + 1 < pts.size() ? k + 1 : k;
    const size_t p = n == k ? (k > 0 ? k - 1 : k) : k;
    const double yaw = std::atan2(pts[n].y - pts[p].y, pts[n].x - pts[p].x);
    plan.push_back({cm.originX() + pts[k].x * res, cm.originY() + pts[k].y * res, yaw});
  }
  if (plan.size() == 1) plan.push_back(plan.back());
  return true;
}

}  // namespace nav
}  // namespace coverage_nav
