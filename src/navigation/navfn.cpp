#include "coverage_nav/navigation/navfn.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace coverage_nav {
namespace nav {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// Dial-style bucket queue over float keys: approximate priority order (a bucket is a
// fraction of one cell's crossing cost), O(1) push and pop. The propagation is
// label-correcting, so the approximation never changes the final potential much.
class BucketQueue {
 public:
  BucketQueue(float width, float max_step)
      : width_(width), buckets_(static_cast<size_t>(max_step / width) + 3) {}
  void push(int cell, float key) {
    size_t b = static_cast<size_t>(key / width_);
    if (size_ == 0) current_ = b;  // the ring starts where the keys start
    b = std::max(b, current_);     // late arrivals join the bucket being served
    buckets_[b % buckets_.size()].items.push_back({cell, key});
    ++size_;
  }
  bool pop(int& cell, float& key) {
    if (size_ == 0) return false;
    // FIFO inside a bucket: the wave front grows evenly, few cells are expanded twice.
    while (buckets_[current_ % buckets_.size()].empty()) buckets_[current_++ % buckets_.size()].clear();
    Bucket& bucket = buckets_[current_ % buckets_.size()];
    cell = bucket.items[bucket.head].first;
    key = bucket.items[bucket.head].second;
    ++bucket.head;
    --size_;
    return true;
  }

 private:
  struct Bucket {
    std::vector<std::pair<int, float>> items;
    size_t head = 0;
    bool empty() const { return head >= items.size(); }
    void clear() { items.clear(), head = 0; }
  };
  float width_;
  std::vector<Bucket> buckets_;
  size_t current_ = 0;
  size_t size_ = 0;
};

// Exact priority order (binary heap).
class HeapQueue {
 public:
  void push(int cell, float key) { heap_.push({key, cell}); }
  bool pop(int& cell, float& key) {
    if (heap_.empty()) return false;
    key = heap_.top().first;
    cell = heap_.top().second;
    heap_.pop();
    return true;
  }

 private:
  std::priority_queue<std::pair<float, int>, std::vector<std::pair<float, int>>, std::greater<>> heap_;
};

}  // namespace

const char* NavfnPlanner::describe(Status s) {
  switch (s) {
    case Status::Ok: return "ok";
    case Status::StartOffMap: return "the robot is outside the global costmap";
    case Status::GoalOffMap: return "the goal is outside the global costmap";
    case Status::GoalInObstacle: return "the goal lies in an obstacle or too close to one";
    case Status::NoPath: return "no path to the goal";
  }
  return "unknown";
}

void NavfnPlanner::buildTravelCosts(const Costmap2D& cm, int sx, int sy) {
  nx_ = cm.sizeX();
  ny_ = cm.sizeY();
  travel_.assign(static_cast<size_t>(nx_) * ny_, 0.0f);
  const auto& d = cm.data();
  const float neutral = static_cast<float>(params_.neutral_cost);
  const float factor = static_cast<float>(params_.cost_factor);
  const int escape = static_cast<int>(params_.escape_distance / cm.resolution());
  for (int y = 0; y < ny_; ++y) {
    for (int x = 0; x < nx_; ++x) {
      const int i = y * nx_ + x;
      uint8_t c = d[i];
      // The robot may stand in the inscribed zone (pushed there, or a new obstacle): let
      // it cross that zone near itself at the highest cost, so that it can get out.
      if (c == kInscribed && std::abs(x - sx) <= escape && std::abs(y - sy) <= escape) c = 252;
      if (c == kNoInformation && params_.allow_unknown) c = 252;
      if (c >= kInscribed) continue;
      travel_[i] = neutral + factor * c;
    }
  }
  const int s = sy * nx_ + sx;
  if (travel_[s] == 0.0f) travel_[s] = neutral + factor * 252;
}

bool NavfnPlanner::findGoalCell(const Costmap2D& cm, int& gx, int& gy) const {
  if (traversable(gy * nx_ + gx)) return true;
  const int r = static_cast<int>(params_.default_tolerance / cm.resolution());
  int best = -1;
  double best_d = 1e18;
  for (int y = std::max(0, gy - r); y <= std::min(ny_ - 1, gy + r); ++y)
    for (int x = std::max(0, gx - r); x <= std::min(nx_ - 1, gx + r); ++x) {
      const double d = std::hypot(x - gx, y - gy);
      if (d <= r && d < best_d && traversable(y * nx_ + x)) best = y * nx_ + x, best_d = d;
    }
  if (best < 0) return false;
  gx = best % nx_;
  gy = best / nx_;
  return true;
}

float NavfnPlanner::updatedPotential(int i) const {
  const int x = i % nx_, y = i / nx_;
  const float l = x > 0 ? pot_[i - 1] : kInf, r = x < nx_ - 1 ? pot_[i + 1] : kInf;
  const float u = y > 0 ? pot_[i - nx_] : kInf, dn = y < ny_ - 1 ? pot_[i + nx_] : kInf;
  const float ta = std::min(l, r), tb = std::min(u, dn);
  const float c = travel_[i];
  const float lo = std::min(ta, tb);
  if (lo == kInf) return kInf;
  const float diff = std::abs(ta - tb);
  if (diff >= c) return lo + c;  // also covers one infinite side
  // Both neighbours within one crossing cost: the front arrives diagonally (Eikonal).
  return 0.5f * (ta + tb + std::sqrt(2.0f * c * c - diff * diff));
}

bool NavfnPlanner::propagate(int start_idx, int goal_idx) {
  pot_.assign(travel_.size(), kInf);
  expansions_ = 0;
  pot_[goal_idx] = 0.0f;
  if (params_.use_dijkstra) propagateDijkstra(start_idx, goal_idx);
  else propagateAStar(start_idx, goal_idx);
  return pot_[start_idx] < kInf;
}

void NavfnPlanner::propagateDijkstra(int start_idx, int goal_idx) {
  const float neutral = static_cast<float>(params_.neutral_cost);
  const float max_cost = neutral + static_cast<float>(params_.cost_factor) * 252.0f;
  BucketQueue queue(0.5f * neutral, max_cost);
  queue.push(goal_idx, 0.0f);
  float stop_key = kInf;
  int i;
  float key;
  const int offsets[4] = {-1, 1, -nx_, nx_};
  while (queue.pop(i, key)) {
    if (key > stop_key) break;
    if (key > pot_[i] + 0.05f) continue;  // stale entry
    ++expansions_;
    // Keep going a few cells past the start so that its neighbourhood has a gradient.
    if (i == start_idx && stop_key == kInf) stop_key = key + 4.0f * neutral;
    const int x = i % nx_;
    for (int k = 0; k < 4; ++k) {
      if ((k == 0 && x == 0) || (k == 1 && x == nx_ - 1)) continue;
      const int n = i + offsets[k];
      if (n < 0 || n >= static_cast<int>(pot_.size()) || !traversable(n)) continue;
      const float p = updatedPotential(n);
      if (p < pot_[n] - 0.05f) {  // well above float noise at large potentials
        pot_[n] = p;
        queue.push(n, p);
      }
    }
  }
}

void NavfnPlanner::propagateAStar(int start_idx, int goal_idx) {
  // A* needs a potential that is final when a cell is popped: 8-connected edge costs
  // (the Eikonal update is not, under A* order). The heuristic is consistent.
  const float neutral = static_cast<float>(params_.neutral_cost);
  const int sx = start_idx % nx_, sy = start_idx / nx_;
  const auto h = [&](int c) { return neutral * std::hypot(float(c % nx_ - sx), float(c / nx_ - sy)); };
  HeapQueue queue;
  queue.push(goal_idx, h(goal_idx));
  std::vector<uint8_t> closed(pot_.size(), 0);
  float stop_key = kInf;
  int i;
  float key;
  while (queue.pop(i, key)) {
    if (key > stop_key) break;
    if (closed[i]) continue;
    closed[i] = 1;
    ++expansions_;
    if (i == start_idx && stop_key == kInf) stop_key = key + 4.0f * neutral;
    const int x = i % nx_, y = i / nx_;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int xx = x + dx, yy = y + dy;
        if ((!dx && !dy) || xx < 0 || yy < 0 || xx >= nx_ || yy >= ny_) continue;
        const int n = yy * nx_ + xx;
        if (closed[n] || !traversable(n)) continue;
        const float p = pot_[i] + travel_[n] * (dx && dy ? static_cast<float>(M_SQRT2) : 1.0f);
        if (p < pot_[n]) {
          pot_[n] = p;
          queue.push(n, p + h(n));
        }
      }
    }
  }
}

NavfnPlanner::Status NavfnPlanner::makePlan(const Costmap2D& cm, const Pose2D& start,
                                            const Pose2D& goal, Path2D& plan) {
  plan.clear();
  int sx, sy, gx, gy;
  if (!cm.worldToMap(start.x, start.y, sx, sy)) return Status::StartOffMap;
  if (!cm.worldToMap(goal.x, goal.y, gx, gy)) return Status::GoalOffMap;
  buildTravelCosts(cm, sx, sy);
  if (!findGoalCell(cm, gx, gy)) return Status::GoalInObstacle;
  if (!propagate(sy * nx_ + sx, gy * nx_ + gx)) return Status::NoPath;
  if (!extractPath(cm, sx, sy, gx, gy, plan)) return Status::NoPath;
  plan.front() = {start.x, start.y, plan.front().yaw};
  plan.back().yaw = goal.yaw;
  // A goal moved by the tolerance stays where the potential led; else land on it exactly.
  int ggx, ggy;
  cm.worldToMap(goal.x, goal.y, ggx, ggy);
  if (ggx == gx && ggy == gy) plan.back() = goal;
  return Status::Ok;
}

}  // namespace nav
}  // namespace coverage_nav
