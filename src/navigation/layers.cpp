// Static and obstacle layers.
#include <algorithm>
#include <cmath>

#include "coverage_nav/navigation/layers.hpp"

namespace coverage_nav {
namespace nav {

// ---------------------------------------------------------------- static layer

uint8_t StaticLayer::translate(int8_t v) const {
  if (v == params_.unknown_cost_value && params_.track_unknown_space) return kNoInformation;
  if (v == params_.unknown_cost_value) return kFreeSpace;
  if (v >= params_.lethal_cost_threshold) return kLethal;
  if (params_.trinary_costmap || v <= 0) return kFreeSpace;
  return static_cast<uint8_t>(v * kLethal / params_.lethal_cost_threshold);
}

void StaticLayer::setMap(int nx, int ny, double res, double ox, double oy,
                         const std::vector<int8_t>& occ, const Pose2D& map_in_global) {
  map_.resize(nx, ny, res, ox, oy, kNoInformation);
  auto& d = map_.data();
  const size_t n = std::min(d.size(), occ.size());
  for (size_t i = 0; i < n; ++i) d[i] = translate(occ[i]);
  map_pose_ = map_in_global;
  has_map_ = true;
  dirty_ = true;
}

void StaticLayer::setMapPose(const Pose2D& p) {
  const bool moved = std::abs(p.x - map_pose_.x) > 1e-4 || std::abs(p.y - map_pose_.y) > 1e-4 ||
                     std::abs(wrapAngle(p.yaw - map_pose_.yaw)) > 1e-4;
  map_pose_ = p;
  dirty_ = dirty_ || moved;
}

void StaticLayer::matchSize(const Costmap2D&) { dirty_ = true; }

bool StaticLayer::sameGeometry(const Costmap2D& m) const {
  return m.sizeX() == map_.sizeX() && m.sizeY() == map_.sizeY() &&
         std::abs(m.resolution() - map_.resolution()) < 1e-9 &&
         std::abs(m.originX() - map_.originX()) < 1e-6 &&
         std::abs(m.originY() - map_.originY()) < 1e-6 && map_pose_.x == 0.0 &&
         map_pose_.y == 0.0 && map_pose_.yaw == 0.0;
}

void StaticLayer::updateBounds(const Costmap2D& master, CellBounds& bounds) {
  if (!has_map_) return;
  // A rolling window sees a different part of the map after every move.
  if (dirty_ || !sameGeometry(master)) bounds.merge(master.fullBounds());
  dirty_ = false;
}

void StaticLayer::updateCosts(Costmap2D& master, const CellBounds& b) {
  if (!has_map_) return;
  if (sameGeometry(master)) {
    for (int y = b.y0; y < b.y1; ++y)
      std::copy(map_.data().begin() + map_.index(b.x0, y), map_.data().begin() + map_.index(b.x1, y),
                master.data().begin() + master.index(b.x0, y));
    return;
  }
  // General case: each master cell centre taken back into the map frame.
  const double c = std::cos(map_pose_.yaw), s = std::sin(map_pose_.yaw);
  for (int y = b.y0; y < b.y1; ++y) {
    for (int x = b.x0; x < b.x1; ++x) {
      double wx, wy;
      master.mapToWorld(x, y, wx, wy);
      const double dx = wx - map_pose_.x, dy = wy - map_pose_.y;
      const uint8_t v = map_.worldCost(c * dx + s * dy, -s * dx + c * dy, kNoInformation);
      if (v != kNoInformation) master.setCost(x, y, v);
    }
  }
}

// ---------------------------------------------------------------- obstacle layer

void ObstacleLayer::matchSize(const Costmap2D& m) {
  grid_.resize(m.sizeX(), m.sizeY(), m.resolution(), m.originX(), m.originY(), defaultValue());
  written_.assign(grid_.data().size(), 0);
  changes_.clear();
  dirty_all_ = true;
}

void ObstacleLayer::shiftOrigin(const Costmap2D& m) {
  if (grid_.sizeX() != m.sizeX() || grid_.sizeY() != m.sizeY()) return matchSize(m);
  grid_.shiftOrigin(m.originX(), m.originY(), defaultValue());
  dirty_all_ = true;
}

void ObstacleLayer::reset() {
  grid_.fill(defaultValue());
  pending_.clear();
  dirty_all_ = true;
}

void ObstacleLayer::resetOutside(double x, double y, double window) {
  int x0, y0, x1, y1;
  grid_.worldToMap(x - window / 2.0, y - window / 2.0, x0, y0);
  grid_.worldToMap(x + window / 2.0, y + window / 2.0, x1, y1);
  for (int cy = 0; cy < grid_.sizeY(); ++cy)
    for (int cx = 0; cx < grid_.sizeX(); ++cx)
      if (cx < x0 || cx > x1 || cy < y0 || cy > y1) grid_.setCost(cx, cy, defaultValue());
  dirty_all_ = true;
}

void ObstacleLayer::write(int x, int y, uint8_t value) {
  const int i = grid_.index(x, y);
  uint8_t& cell = grid_.data()[i];
  if (cell == value) return;
  if (!written_[i]) {
    written_[i] = 1;
    changes_.push_back({i, cell});
  }
  cell = value;
}

void ObstacleLayer::raytrace(const Observation& obs, const Point2D& end) {
  int ox, oy;
  if (!grid_.worldToMap(obs.origin.x, obs.origin.y, ox, oy)) return;
  double ex = end.x - obs.origin.x, ey = end.y - obs.origin.y;
  const double len = std::hypot(ex, ey);
  if (len > obs.raytrace_range && len > 0.0) {
    ex *= obs.raytrace_range / len;
    ey *= obs.raytrace_range / len;
  }
  int tx, ty;
  grid_.worldToMap(obs.origin.x + ex, obs.origin.y + ey, tx, ty);
  // The end cell itself is left alone: it holds the return (marking decides about it).
  walkLine(ox, oy, tx, ty, [&](int x, int y) {
    if (!grid_.inside(x, y) || (x == tx && y == ty)) return false;
    write(x, y, kFreeSpace);
    return true;
  });
}

void ObstacleLayer::mark(const Observation& obs) {
  const double r2 = obs.obstacle_range * obs.obstacle_range;
  for (const auto& p : obs.hits) {
    const double dx = p.x - obs.origin.x, dy = p.y - obs.origin.y;
    if (dx * dx + dy * dy > r2) continue;
    int mx, my;
    if (!grid_.worldToMap(p.x, p.y, mx, my)) continue;
    write(mx, my, kLethal);
  }
}

void ObstacleLayer::updateBounds(const Costmap2D& master, CellBounds& bounds) {
  // Clear first, then mark: a return always wins over a ray passing through its cell.
  for (const auto& obs : pending_) {
    if (!obs.clearing) continue;
    for (const auto& p : obs.hits) raytrace(obs, p);
    for (const auto& p : obs.free_ends) raytrace(obs, p);
  }
  for (const auto& obs : pending_)
    if (obs.marking) mark(obs);
  pending_.clear();
  // Only cells whose value differs from before the update need repainting (a wall seen
  // again, or cleared by a grazing ray and marked again, changes nothing).
  CellBounds touched;
  const int nx = grid_.sizeX();
  for (const Change& c : changes_) {
    written_[c.index] = 0;
    if (grid_.data()[c.index] != c.before) touched.expand(c.index % nx, c.index / nx);
  }
  changes_.clear();
  if (dirty_all_) touched = master.fullBounds();
  dirty_all_ = false;
  bounds.merge(touched);
}

void ObstacleLayer::updateCosts(Costmap2D& master, const CellBounds& b) {
  // costmap_2d's updateWithMax: unknown layer cells leave the master alone, known ones
  // overwrite an unknown master cell or raise a known one.
  for (int y = b.y0; y < b.y1; ++y) {
    for (int x = b.x0; x < b.x1; ++x) {
      const uint8_t v = grid_.cost(x, y);
      if (v == kNoInformation) continue;
      const uint8_t old = master.cost(x, y);
      if (old == kNoInformation || old < v) master.setCost(x, y, v);
    }
  }
}

}  // namespace nav
}  // namespace coverage_nav
