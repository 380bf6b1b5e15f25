#include <cmath>

#include "coverage_nav/navigation/layers.hpp"

namespace coverage_nav {
namespace nav {

void LayeredCostmap::resize(int nx, int ny, double res, double ox, double oy) {
  master_.resize(nx, ny, res, ox, oy, track_unknown_ ? kNoInformation : kFreeSpace);
  for (auto& l : layers_) l->matchSize(master_);
  dirty_all_ = true;
}

void LayeredCostmap::resetLayers() {
  for (auto& l : layers_) l->reset();
  dirty_all_ = true;
}

void LayeredCostmap::update(double robot_x, double robot_y) {
  const uint8_t background = track_unknown_ ? kNoInformation : kFreeSpace;
  if (rolling_) {
    const double ox = robot_x - master_.sizeXWorld() / 2.0;
    const double oy = robot_y - master_.sizeYWorld() / 2.0;
    const double old_x = master_.originX(), old_y = master_.originY();
    master_.shiftOrigin(ox, oy, background);
    if (master_.originX() != old_x || master_.originY() != old_y) {
      for (auto& l : layers_) l->shiftOrigin(master_);
      dirty_all_ = true;
    }
  }
  CellBounds bounds;
  for (auto& l : layers_) l->updateBounds(master_, bounds);
  if (dirty_all_) bounds = master_.fullBounds();
  dirty_all_ = false;
  int pad = 0;
  for (auto& l : layers_) pad = std::max(pad, l->boundsPadding());
  bounds = bounds.padded(pad, master_.sizeX(), master_.sizeY());
  last_bounds_ = bounds;
  if (bounds.empty()) return;
  master_.fillBounds(bounds, background);
  for (auto& l : layers_) l->updateCosts(master_, bounds);
}

}  // namespace nav
}  // namespace coverage_nav
