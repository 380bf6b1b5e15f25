// People layer: each live track's predicted path rasterised as a capsule of lethal cells,
// repainted every update (the prediction moves with time); the cells of the last update's
// capsules are in the bounds of the next, so a track that left or went stale is cleared.
#include "coverage_nav/navigation/people_layer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace coverage_nav {
namespace nav {

namespace {

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", v);
  return buf;
}

/** "" when v is finite, else "<name> is nan" / "<name> is inf" / "<name> is -inf". */
std::string finite(const char* name, double v) {
  if (std::isfinite(v)) return "";
  return std::string(name) + " is " + number(v);
}

/** The track in the global frame, given the pose of its own frame there. */
MovingTrack moved(const MovingTrack& t, const Pose2D& frame) {
  const Pose2D p = compose(frame, {t.x, t.y, 0.0});
  const double c = std::cos(frame.yaw), s = std::sin(frame.yaw);
  MovingTrack out = t;
  out.x = p.x;
  out.y = p.y;
  out.vx = c * t.vx - s * t.vy;
  out.vy = s * t.vx + c * t.vy;
  return out;
}

double distanceToSegment(const Point2D& a, const Point2D& b, double x, double y) {
  const double ex = b.x - a.x, ey = b.y - a.y, len2 = ex * ex + ey * ey;
  const double t = len2 > 0.0 ? std::clamp(((x - a.x) * ex + (y - a.y) * ey) / len2, 0.0, 1.0) : 0.0;
  return std::hypot(x - a.x - t * ex, y - a.y - t * ey);
}

}  // namespace

std::string checkPeopleLayerParams(const PeopleLayerParams& p) {
  const std::pair<const char*, double> positive[] = {
      {"horizon", p.horizon}, {"stale_after", p.stale_after}, {"max_speed", p.max_speed}};
  for (const auto& [name, v] : positive)
    if (!(std::isfinite(v) && v > 0.0)) return std::string(name) + " must be > 0, got " + number(v);
  if (!(std::isfinite(p.margin) && p.margin >= 0.0)) return "margin must be >= 0, got " + number(p.margin);
  return "";
}

std::string checkTrack(const MovingTrack& t) {
  const std::pair<const char*, double> fields[] = {
      {"position.x", t.x}, {"position.y", t.y}, {"velocity.x", t.vx}, {"velocity.y", t.vy},
      {"radius", t.radius}, {"stamp", t.stamp}};
  for (const auto& [name, v] : fields) {
    const std::string why = finite(name, v);
    if (!why.empty()) return why;
  }
  if (t.radius < 0.0) return "radius is negative (" + number(t.radius) + ")";
  return "";
}

std::vector<std::string> PeopleLayer::setTracks(const std::vector<MovingTrack>& tracks, double now,
                                                const Pose2D& frame) {
  std::vector<std::string> refused;
  tracks_.clear();
  for (const MovingTrack& t : tracks) {
    std::string why = checkTrack(t);
    if (why.empty() && now - t.stamp > params_.stale_after)
      why = "stamp is " + number(now - t.stamp) + " s old (stale_after " + number(params_.stale_after) + ")";
    if (why.empty() && t.stamp - now > params_.stale_after)
      why = "stamp is " + number(t.stamp - now) + " s in the future";
    if (why.empty()) tracks_.push_back(moved(t, frame));
    else refused.push_back("track " + std::to_string(t.id) + ": " + why);
  }
  return refused;
}

bool PeopleLayer::predict(const MovingTrack& t, Capsule& out) const {
  const double age = now_ - t.stamp;
  if (age > params_.stale_after) return false;
  const double speed = std::hypot(t.vx, t.vy);
  const double scale = speed > params_.max_speed ? params_.max_speed / speed : 1.0;
  const double vx = t.vx * scale, vy = t.vy * scale;
  const double ahead = std::max(age, 0.0);  // a stamp a little ahead of our clock: no prediction back
  out.a = {t.x + vx * ahead, t.y + vy * ahead};
  out.b = {out.a.x + vx * params_.horizon, out.a.y + vy * params_.horizon};
  out.radius = t.radius + params_.margin;
  return true;
}

CellBounds PeopleLayer::cellsOf(const Costmap2D& m, const Capsule& c) {
  const double reach = c.radius + m.resolution();
  const double lo_x = (std::min(c.a.x, c.b.x) - reach - m.originX()) / m.resolution();
  const double hi_x = (std::max(c.a.x, c.b.x) + reach - m.originX()) / m.resolution();
  const double lo_y = (std::min(c.a.y, c.b.y) - reach - m.originY()) / m.resolution();
  const double hi_y = (std::max(c.a.y, c.b.y) + reach - m.originY()) / m.resolution();
  // Clipped in doubles first: a track kilometres away must not overflow an int.
  const auto clip = [](double v, int n) { return static_cast<int>(std::clamp(std::floor(v), 0.0, double(n))); };
  CellBounds b{clip(lo_x, m.sizeX()), clip(lo_y, m.sizeY()), clip(hi_x + 1.0, m.sizeX()), clip(hi_y + 1.0, m.sizeY())};
  return b.empty() ? CellBounds{} : b;
}

void PeopleLayer::matchSize(const Costmap2D&) {
  painted_ = {};  // the master repaints everything after a resize or a shift
}

void PeopleLayer::updateBounds(const Costmap2D& master, CellBounds& bounds) {
  bounds.merge(painted_);  // last update's paths: cleared unless painted again
  capsules_.clear();
  painted_ = {};
  for (const MovingTrack& t : tracks_) {
    Capsule c;
    if (!predict(t, c)) continue;
    c.cells = cellsOf(master, c);
    if (c.cells.empty()) continue;  // off the grid
    painted_.merge(c.cells);
    capsules_.push_back(c);
  }
  bounds.merge(painted_);
}

void PeopleLayer::paint(Costmap2D& master, const Capsule& c, const CellBounds& b) {
  const int x0 = std::max(b.x0, c.cells.x0), x1 = std::min(b.x1, c.cells.x1);
  const int y0 = std::max(b.y0, c.cells.y0), y1 = std::min(b.y1, c.cells.y1);
  const double reach = c.radius + 0.5 * master.resolution();
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      double wx, wy;
      master.mapToWorld(x, y, wx, wy);
      if (distanceToSegment(c.a, c.b, wx, wy) <= reach) master.setCost(x, y, kLethal);
    }
}

void PeopleLayer::updateCosts(Costmap2D& master, const CellBounds& bounds) {
  for (const Capsule& c : capsules_) paint(master, c, bounds);
}

void PeopleLayer::reset() {
  tracks_.clear();
}

}  // namespace nav
}  // namespace coverage_nav
