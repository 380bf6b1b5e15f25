// Micro-benchmarks of the navigation cores: DWA cycle, global plan on a 600 x 600
// costmap, costmap update per scan (the local one also with a people layer of 3 walkers).
// Prints one JSON object (medians in ms).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>

#include "coverage_nav/navigation/dwa.hpp"
#include "coverage_nav/navigation/footprint.hpp"
#include "coverage_nav/navigation/layers.hpp"
#include "coverage_nav/navigation/navfn.hpp"
#include "coverage_nav/navigation/people_layer.hpp"

using namespace coverage_nav::nav;
using Clock = std::chrono::steady_clock;

namespace {

const Polygon kFootprint{{0.40, 0.42}, {-0.40, 0.42}, {-0.40, -0.42}, {0.40, -0.42}};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

template <typename F>
std::vector<double> timeIt(int n, F&& f) {
  std::vector<double> ms;
  for (int i = 0; i < n; ++i) {
    const auto t0 = Clock::now();
    f(i);
    ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  }
  return ms;
}

InflationParams inflation() {
  InflationParams p;
  p.inflation_radius = 1.0;
  p.cost_scaling_factor = 3.0;
  p.inscribed_radius = inscribedRadius(kFootprint);
  return p;
}

// 30 x 30 m at 0.05 m: outer walls and a field of random pillars and wall pieces.
std::vector<int8_t> worldMap(int n, std::mt19937& rng) {
  std::vector<int8_t> occ(static_cast<size_t>(n) * n, 0);
  std::uniform_int_distribution<int> u(20, n - 40);
  for (int k = 0; k < n; ++k) occ[k] = occ[(n - 1) * n + k] = occ[k * n] = occ[k * n + n - 1] = 100;
  for (int k = 0; k < 60; ++k) {
    const int x = u(rng), y = u(rng), w = 4 + u(rng) % 20, h = 4 + u(rng) % 6;
    for (int yy = y; yy < y + (k % 2 ? w : h); ++yy)
      for (int xx = x; xx < x + (k % 2 ? h : w); ++xx) occ[yy * n + xx] = 100;
  }
  return occ;
}

// A 360-beam scan from (x, y) against a ring of obstacles 3 m away.
Observation scan(double x, double y, std::mt19937& rng) {
  Observation o;
  o.origin = {x, y};
  o.obstacle_range = 5.0;
  o.raytrace_range = 6.0;
  std::uniform_real_distribution<double> r(2.0, 5.5);
  for (int k = 0; k < 512; ++k) {
    const double a = 2 * M_PI * k / 512, d = r(rng);
    o.hits.push_back({x + d * std::cos(a), y + d * std::sin(a)});
  }
  return o;
}

// Local rolling costmap 6 x 6 m: obstacle (+ people) + inflation.
struct Local {
  std::shared_ptr<ObstacleLayer> obs = std::make_shared<ObstacleLayer>(false);
  std::shared_ptr<PeopleLayer> people;
  LayeredCostmap costmap{true, false};
  explicit Local(bool with_people) {
    costmap.addLayer(obs);
    if (with_people) costmap.addLayer(people = std::make_shared<PeopleLayer>(PeopleLayerParams{}));
    costmap.addLayer(std::make_shared<InflationLayer>(inflation()));
    costmap.resize(120, 120, 0.05, 0, 0);
  }
};

// ms per scan update; with a people layer, 3 walkers at 1 m/s whose tracks come with every
// scan (as people/tracks does).
std::vector<double> localUpdates(Local& local, std::mt19937& rng) {
  return timeIt(50, [&](int i) {
    const double x = 10.0 + 0.05 * i, t = 0.1 * i;
    local.obs->addObservation(scan(x, 10.0, rng));
    if (local.people) {
      local.people->setTracks({{1, 8.0 + t, 11.5, 1.0, 0.0, 0.3, t}, {2, 12.0, 8.0 + t, 0.0, 1.0, 0.3, t},
                               {3, 13.0 - t, 10.5, -1.0, 0.0, 0.3, t}}, t);
      local.people->setTime(t);
    }
    local.costmap.update(x, 10.0);
  });
}

}  // namespace

int main() {
  std::mt19937 rng(4);
  const int n = 600;
  const std::vector<int8_t> occ = worldMap(n, rng);

  // Global costmap: static + obstacle + inflation; update per scan (bounded).
  auto stat = std::make_shared<StaticLayer>(StaticLayerParams{});
  auto obs = std::make_shared<ObstacleLayer>(true);
  auto infl = std::make_shared<InflationLayer>(inflation());
  LayeredCostmap global(false, true);
  global.addLayer(stat);
  global.addLayer(obs);
  global.addLayer(infl);
  global.resize(n, n, 0.05, 0, 0);
  stat->setMap(n, n, 0.05, 0, 0, occ);
  global.update(0, 0);
  const auto global_update = timeIt(50, [&](int i) {
    obs->addObservation(scan(5.0 + 0.3 * i, 15.0, rng));
    global.update(0, 0);
  });

  Local local(false), with_people(true);
  const auto local_update = localUpdates(local, rng);
  const auto people_update = localUpdates(with_people, rng);

  // Global plan corner to corner on the 600 x 600 map (free cells found near the corners).
  NavfnPlanner planner;
  const Costmap2D& gcm = global.costmap();
  Path2D plan;
  const auto plan_ms = timeIt(10, [&](int) { planner.makePlan(gcm, {1.5, 1.5, 0}, {28.5, 28.5, 0}, plan); });
  const bool planned = !plan.empty();

  // DWA on the local costmap with a straight plan through it.
  DwaPlanner dwa;
  dwa.setFootprint(kFootprint, infl->costAt(circumscribedRadius(kFootprint)));
  Path2D line;
  for (int k = 0; k <= 200; ++k) line.push_back({10.0 + 0.05 * k, 10.0, 0.0});
  dwa.setPlan(line);
  Twist2D cmd;
  const Pose2D pose{12.45, 10.0, 0.2};
  const auto dwa_ms = timeIt(200, [&](int) { dwa.computeVelocity(local.costmap.costmap(), pose, {0.5, 0.0}, cmd); });

  std::printf("{\"dwa_cycle_ms\": %.3f, \"dwa_samples\": %d, \"global_plan_ms\": %.3f, "
              "\"global_plan_found\": %s, \"global_plan_size\": %d, \"costmap_update_ms\": %.3f, "
              "\"global_costmap_update_ms\": %.3f, \"local_costmap_update_ms\": %.3f, "
              "\"local_people_update_ms\": %.3f}\n",
              median(dwa_ms), dwa.evaluated(), median(plan_ms), planned ? "true" : "false", n,
              std::max(median(global_update), median(local_update)), median(global_update),
              median(local_update), median(people_update));
  return 0;
}
