// The terrain-following ground (TerrainTracer) and the drop-off marks (DropoffDetector) on
// clouds cast analytically from an OS0-like 32x512 lidar 0.5 m above the ground (as
// config/robot.yaml mounts it) onto ramps, side slopes, berms, drop-offs and open flat ground.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <set>
#include <utility>

#include <Eigen/Geometry>

#include "coverage_nav/cloud_filter.h"
#include "coverage_nav/scan_binner.h"
#include "coverage_nav/synthetic_lidar.h"

using namespace coverage_nav;
namespace syn = coverage_nav::synthetic;

namespace {

const float kDeg = float(M_PI) / 180.f;

Eigen::Isometry3f sensorMount() {
  Eigen::Isometry3f t = Eigen::Isometry3f::Identity();
  t.translation() = Eigen::Vector3f(0.f, 0.f, 0.5f);
  return t;
}

// Open terrain: no yard walls, no boxes; dust and self-hits as in the yard scene.
syn::Scene openTerrain(std::function<float(float, float)> terrain) {
  syn::Scene s = syn::defaultScene(32, 512);
  s.boxes.clear();
  s.wall_height = -1e3f;  // below any ray: no walls
  s.terrain = std::move(terrain);
  return s;
}

struct FilterRun {
  syn::Scan scan;
  CloudFilter filter;
  Cloud obstacles, flat;
  std::vector<float> ranges;  // /scan, binned from the band as the node does
  ScanParams sp;
};

void runOn(const syn::Scene& scene, FilterRun& run) {
  run.scan = syn::render(scene);
  run.filter.filter(run.scan.cloud, sensorMount(), run.obstacles, run.flat);
  binScan(run.filter.band(), run.sp, run.ranges);
}

using Cell = std::pair<int, int>;
Cell cellOf(float x, float y) { return {int(std::floor(x / 0.5f)), int(std::floor(y / 0.5f))}; }

// Of the 0.5 m cells inside `region` that hold a ground return, the fraction that also hold
// an obstacle point of /points_2d: the false-obstacle rate of traversable terrain.
double falseObstacleCellRate(const FilterRun& run, const std::function<bool(float, float)>& region, std::size_t* seen) {
  std::set<Cell> ground, marked;
  for (std::size_t i = 0; i < run.scan.cloud.size(); ++i) {
    const auto& q = run.scan.cloud.points[i];
    if (run.scan.label[i] != syn::kGround || !region(q.x, q.y)) continue;
    ground.insert(cellOf(q.x, q.y));
  }
  for (const auto& q : run.flat.points)
    if (region(q.x, q.y) && ground.count(cellOf(q.x, q.y))) marked.insert(cellOf(q.x, q.y));
  *seen = ground.size();
  return ground.empty() ? 0.0 : double(marked.size()) / ground.size();
}

// The /scan bins within +-half_width of straight ahead (bearing 0), with their bearing.
std::vector<std::pair<double, float>> binsAhead(const FilterRun& run, double half_width) {
  std::vector<std::pair<double, float>> out;
  for (int i = 0; i < run.sp.size(); ++i) {
    const double a = run.sp.angle_min + i * run.sp.angle_increment;
    if (std::abs(a) <= half_width) out.emplace_back(a, run.ranges[i]);
  }
  return out;
}

float ramp15(float x, float /*y*/) {
  // From 3 m ahead up 15 deg to a bench 2.4 m higher at 12 m.
  return std::tan(15.f * kDeg) * std::clamp(x - 3.f, 0.f, 9.f);
}

// A 0.3 m safety berm across the path, faces at the angle of repose (37 deg), 0.2 m crown.
std::function<float(float, float)> berm(float foot, float height = 0.3f) {
  return [foot, height](float x, float) {
    const float run = height / std::tan(37.f * kDeg), crown = 0.2f;
    const float u = x - foot;
    if (u <= 0.f || u >= 2.f * run + crown) return 0.f;
    return std::min({height, u / run * height, (2.f * run + crown - u) / run * height});
  };
}

// A crest edge across the path: the platform ends at `edge`, the ground beyond is `depth` lower.
std::function<float(float, float)> dropOff(float edge, float depth) {
  return [edge, depth](float x, float) { return x < edge ? 0.f : -depth; };
}

}  // namespace

TEST(Terrain, A15DegRampAheadIsGround) {
  FilterRun run;
  runOn(openTerrain(ramp15), run);
  std::size_t seen = 0;
  const double rate = falseObstacleCellRate(run, [](float x, float) { return x > 3.f && x < 12.f; }, &seen);
  EXPECT_GT(seen, 150u);
  EXPECT_LE(rate, 0.01);
  EXPECT_EQ(run.filter.counts().drop_edges, 0u);
}

TEST(Terrain, A10DegSideSlopeIsGround) {
  // The bank of a road cut: the ground rises at 10 deg from 2 m to the left.
  FilterRun run;
  runOn(openTerrain([](float, float y) { return std::tan(10.f * kDeg) * std::max(y - 2.f, 0.f); }), run);
  std::size_t seen = 0;
  const double rate = falseObstacleCellRate(run, [](float, float y) { return y > 2.f; }, &seen);
  EXPECT_GT(seen, 150u);
  EXPECT_LE(rate, 0.01);
  EXPECT_EQ(run.filter.counts().drop_edges, 0u);
}

TEST(Terrain, A30cmBermIsAnObstacleOnEveryBearingAcrossIt) {
  for (const float foot : {2.0f, 2.5f, 3.0f}) {
    FilterRun run;
    runOn(openTerrain(berm(foot)), run);
    const float far_foot = foot + 2.f * 0.3f / std::tan(37.f * kDeg) + 0.2f;
    int bins = 0;
    for (const auto& [a, r] : binsAhead(run, 40.0 * kDeg)) {
      ++bins;
      EXPECT_GE(r, foot / std::cos(a) - 0.05) << "berm at " << foot << " m, bearing " << a / kDeg;
      EXPECT_LE(r, far_foot / std::cos(a)) << "berm at " << foot << " m, bearing " << a / kDeg;
    }
    EXPECT_EQ(bins, 79);
  }
}

TEST(Terrain, DropOffsOf50cmAnd1mAreMarkedFrom4To6mAtOrBeforeTheEdge) {
  for (const float depth : {0.5f, 1.0f}) {
    for (const float edge : {4.0f, 5.0f, 6.0f}) {
      FilterRun run;
      runOn(openTerrain(dropOff(edge, depth)), run);
      EXPECT_GE(run.filter.counts().drop_edges, 40u) << depth << " m drop at " << edge << " m";
      int bins = 0;
      for (const auto& [a, r] : binsAhead(run, 30.0 * kDeg)) {
        // Bearings on which the edge lies between the ground rings of a 0.5 m high 32-beam
        // lidar at 3.92 and 6.57 m (flat ground): the outer ring should fall beyond the edge.
        if (edge / std::cos(a) > 6.4) continue;
        ++bins;
        // The mark stands on the last ground before the edge: the 3.92 m ring.
        EXPECT_LE(r, edge / std::cos(a) + 0.05) << depth << " m drop at " << edge << " m, " << a / kDeg;
        EXPECT_GE(r, 3.85) << depth << " m drop at " << edge << " m, " << a / kDeg;
      }
      EXPECT_GE(bins, 39);
      // In /points_obstacles too, in the height band above the crest.
      int marks = 0;
      for (const auto& q : run.obstacles.points) marks += q.x > 3.5f && q.x <= edge && std::abs(q.y) < 2.f;
      EXPECT_GE(marks, 10) << depth << " m drop at " << edge << " m";
    }
  }
}

TEST(Terrain, OpenFlatGroundHasNoObstacleAndNoDropLevelOrTilted) {
  const float k = kDeg;
  for (const Eigen::Matrix3f& r :
       {Eigen::Matrix3f(Eigen::Matrix3f::Identity()),
        Eigen::Matrix3f((Eigen::AngleAxisf(10 * k, Eigen::Vector3f::UnitY()) *
                         Eigen::AngleAxisf(10 * k, Eigen::Vector3f::UnitX())).toRotationMatrix()),
        Eigen::Matrix3f(Eigen::AngleAxisf(-8 * k, Eigen::Vector3f::UnitY()).toRotationMatrix())}) {
    syn::Scan scan = syn::render(openTerrain([](float, float) { return 0.f; }));
    syn::rotate(scan, r);
    CloudFilter filter;
    Cloud obstacles, flat;
    filter.filter(scan.cloud, sensorMount(), obstacles, flat);
    // Beyond 19.75 m the lowest beam sees no ground: the sky there is no drop-off.
    EXPECT_EQ(filter.counts().drop_edges, 0u);
    EXPECT_LE(flat.size(), 3u);  // a dust or self return that survives, at most
  }
}

TEST(Terrain, AReturnRaisedOffLevelGroundMakesNoDropOffBeyondIt) {
  // Dust over the ground that outlier removal keeps (a few neighbours alike, as on the
  // circuit bag): the 3.92 m ring (row 18, -7.26 deg) of 6 columns returns 0.11 m up at
  // 3.1 m instead, climbable from the 2.79 m ring. Continued rising from there, the ground
  // ahead stood ~0.5 m above the 6.57 m ring's real ground: a false edge.
  syn::Scan scan = syn::render(openTerrain([](float, float) { return 0.f; }));
  const int w = static_cast<int>(scan.cloud.width);
  for (int c = 0; c < 6; ++c) {
    const float az = 2.f * float(M_PI) * c / w;
    scan.cloud.points[18 * w + c] = pcl::PointXYZ(3.1f * std::cos(az), 3.1f * std::sin(az), 0.11f - 0.5f);
  }
  CloudFilter filter;
  Cloud obstacles, flat;
  filter.filter(scan.cloud, sensorMount(), obstacles, flat);
  EXPECT_EQ(filter.counts().drop_edges, 0u);
}
