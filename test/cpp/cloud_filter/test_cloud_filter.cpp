// Unit tests of the cloud filter's stages and of the whole filter on a raycast scene.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <unordered_map>

#include <Eigen/Geometry>

#include "coverage_nav/cloud_filter.h"
#include "coverage_nav/cloud_io.h"
#include "coverage_nav/scan_binner.h"
#include "coverage_nav/synthetic_lidar.h"

using namespace coverage_nav;
namespace syn = coverage_nav::synthetic;

namespace {

const float kNan = std::numeric_limits<float>::quiet_NaN();

Eigen::Isometry3f sensorMount(float z = 0.5f) {
  Eigen::Isometry3f t = Eigen::Isometry3f::Identity();
  t.translation() = Eigen::Vector3f(0.f, 0.f, z);
  return t;
}

Eigen::Matrix3f tilt(float deg_x, float deg_y) {
  const float k = float(M_PI) / 180.f;
  return (Eigen::AngleAxisf(deg_y * k, Eigen::Vector3f::UnitY()) *
          Eigen::AngleAxisf(deg_x * k, Eigen::Vector3f::UnitX())).toRotationMatrix();
}

struct Figures {
  double kept = 0.0;  // obstacle and wall returns in the height band represented in the flat cloud
  double leak = 0.0;  // flat points that come from ground, self or outlier returns
  std::size_t outputs = 0;
};

// Scores a filter run against the scene's labels. Output points are real input points
// (the VoxelGrid keeps one), so each one's label is found by exact position.
Figures score(const syn::Scan& scan, const Eigen::Isometry3f& mount, const CloudFilterParams& p, const Cloud& obstacles,
              const Cloud& flat) {
  std::vector<Eigen::Vector3f> base(scan.cloud.size());
  for (std::size_t i = 0; i < scan.cloud.size(); ++i) {
    const auto& q = scan.cloud.points[i];
    base[i] = mount * Eigen::Vector3f(q.x, q.y, q.z);
  }
  Figures f;
  f.outputs = obstacles.size();
  // Input points hashed on a 1 cm grid: each output point finds its source among the
  // points of its own and the 26 neighbouring cells.
  std::unordered_map<uint64_t, std::vector<std::size_t>> grid;
  for (std::size_t i = 0; i < base.size(); ++i)
    if (base[i].allFinite()) grid[VoxelHash::key(base[i].x(), base[i].y(), base[i].z(), 100.f)].push_back(i);
  std::size_t leaked = 0;
  for (const auto& o : obstacles.points) {
    const Eigen::Vector3f q(o.x, o.y, o.z);
    std::size_t best = 0;
    float bd = std::numeric_limits<float>::max();
    const int ix = int(std::floor(o.x * 100.f)), iy = int(std::floor(o.y * 100.f)), iz = int(std::floor(o.z * 100.f));
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          auto it = grid.find(VoxelHash::key(ix + dx, iy + dy, iz + dz));
          if (it == grid.end()) continue;
          for (std::size_t i : it->second) {
            const float d = (base[i] - q).squaredNorm();
            if (d < bd) { bd = d; best = i; }
          }
        }
    EXPECT_LT(bd, 1e-6f) << "an output point matches no input point";
    const uint8_t l = scan.label[best];
    leaked += l == syn::kGround || l == syn::kSelf || l == syn::kOutlier;
  }
  f.leak = obstacles.empty() ? 0.0 : double(leaked) / obstacles.size();

  const float reach = float(p.voxel_size * std::sqrt(2.0) + 1e-3);
  std::size_t wanted = 0, kept = 0;
  for (std::size_t i = 0; i < base.size(); ++i) {
    const uint8_t l = scan.label[i];
    if (l != syn::kWall && l != syn::kObstacle) continue;
    const float h = scan.height[i];
    if (h < p.min_obstacle_height + 0.05 || h > p.max_obstacle_height - 0.05) continue;
    ++wanted;
    for (const auto& o : flat.points) {
      if (std::hypot(o.x - base[i].x(), o.y - base[i].y()) <= reach) { ++kept; break; }
    }
  }
  f.kept = wanted ? double(kept) / wanted : 1.0;
  return f;
}

Figures runScene(const Eigen::Matrix3f& rotation, int channels = 32, int columns = 512) {
  syn::Scan scan = syn::render(syn::defaultScene(channels, columns));
  syn::rotate(scan, rotation);
  CloudFilter filter;
  Cloud obstacles, flat;
  filter.filter(scan.cloud, sensorMount(), obstacles, flat);
  return score(scan, sensorMount(), filter.params(), obstacles, flat);
}

}  // namespace

TEST(CloudFilterStages, ValidMaskDropsNanZeroAndOutOfBand) {
  Cloud c;
  c.push_back(pcl::PointXYZ(kNan, 0.f, 0.f));
  c.push_back(pcl::PointXYZ(0.f, 0.f, 0.f));
  c.push_back(pcl::PointXYZ(0.1f, 0.f, 0.f));   // nearer than min_range
  c.push_back(pcl::PointXYZ(5.f, 0.f, 0.f));    // kept
  c.push_back(pcl::PointXYZ(40.f, 0.f, 0.f));   // beyond max_range
  const auto m = validMask(c, 0.3, 35.0);
  EXPECT_EQ(m, (std::vector<uint8_t>{0, 0, 0, 1, 0}));
}

TEST(CloudFilterStages, IsolatedReturnInAWallIsRemovedOrganized) {
  // A 5 x 20 range image of a wall at 10 m with one dust return at 2 m in the middle.
  Cloud c;
  c.width = 20;
  c.height = 5;
  for (int r = 0; r < 5; ++r)
    for (int k = 0; k < 20; ++k) c.push_back(pcl::PointXYZ(10.f, 0.1f * k, 0.2f * r));
  c.width = 20;
  c.height = 5;
  c.points[2 * 20 + 7] = pcl::PointXYZ(2.f, 0.02f * 7, 0.04f * 2);
  CloudFilterParams p;
  auto mask = validMask(c, p.min_range, p.max_range);
  removeIsolated(c, p, mask);
  int kept = 0;
  for (auto m : mask) kept += m;
  EXPECT_EQ(mask[2 * 20 + 7], 0);
  EXPECT_EQ(kept, 99);
}

TEST(CloudFilterStages, IsolatedReturnIsRemovedUnorganized) {
  Cloud c;
  for (int k = 0; k < 50; ++k) c.push_back(pcl::PointXYZ(5.f, 0.05f * k, 0.5f));
  c.push_back(pcl::PointXYZ(2.f, -2.f, 1.f));
  CloudFilterParams p;
  auto mask = validMask(c, p.min_range, p.max_range);
  removeIsolated(c, p, mask);
  EXPECT_EQ(mask.back(), 0);
  for (int k = 0; k < 50; ++k) EXPECT_EQ(mask[k], 1) << k;
}

TEST(CloudFilterStages, BodyBoxIncludesPadding) {
  CloudFilterParams p;
  EXPECT_TRUE(inBody(p, 0.45f, 0.f, 0.2f));
  EXPECT_FALSE(inBody(p, 0.55f, 0.f, 0.2f));
  EXPECT_FALSE(inBody(p, 0.f, 0.f, 0.7f));
}

TEST(GroundEstimator, FindsTheTiltedPlaneOfASlope) {
  syn::Scan scan = syn::render(syn::defaultScene(32, 512));
  syn::rotate(scan, tilt(10.f, 10.f));
  CloudFilter filter;
  Cloud obstacles, flat;
  filter.filter(scan.cloud, sensorMount(), obstacles, flat);
  // Ground points, rotated about the sensor: z = a x + b y + c with the rotated normal.
  const Eigen::Vector3f n = tilt(10.f, 10.f) * Eigen::Vector3f::UnitZ();
  const GroundPlane& g = filter.ground().plane();
  EXPECT_NEAR(g.a, -n.x() / n.z(), 0.01);
  EXPECT_NEAR(g.b, -n.y() / n.z(), 0.01);
  EXPECT_GT(g.inliers, 50);
}

TEST(CloudFilter, KeepsObstaclesAndDropsGroundSelfAndDustOnFlatGround) {
  const Figures f = runScene(Eigen::Matrix3f::Identity());
  EXPECT_GT(f.outputs, 500u);
  EXPECT_GE(f.kept, 0.99);
  EXPECT_LE(f.leak, 0.005);
}

TEST(CloudFilter, KeepsObstaclesAndDropsGroundWhenTilted10DegAboutXAndY) {
  for (const auto& r : {tilt(10.f, 10.f), tilt(-10.f, 10.f), tilt(10.f, -10.f)}) {
    const Figures f = runScene(r);
    EXPECT_GE(f.kept, 0.99);
    EXPECT_LE(f.leak, 0.005);
  }
}

TEST(CloudFilter, HoldsTheFiguresAt64x1024FlatAndTilted) {
  for (const auto& r : {Eigen::Matrix3f(Eigen::Matrix3f::Identity()), tilt(10.f, 10.f), tilt(-10.f, -10.f)}) {
    const Figures f = runScene(r, 64, 1024);
    EXPECT_GT(f.outputs, 2000u);
    EXPECT_GE(f.kept, 0.99);
    EXPECT_LE(f.leak, 0.005);
  }
}

TEST(CloudFilter, EmptyAndAllNanCloudsGiveEmptyOutputs) {
  CloudFilter filter;
  Cloud empty, obstacles, flat;
  filter.filter(empty, sensorMount(), obstacles, flat);
  EXPECT_TRUE(obstacles.empty());
  Cloud nans;
  nans.width = 4;
  nans.height = 2;
  nans.points.assign(8, pcl::PointXYZ(kNan, kNan, kNan));
  FilterStages stages;
  filter.filter(nans, sensorMount(), obstacles, flat, &stages);
  EXPECT_TRUE(obstacles.empty());
  EXPECT_TRUE(flat.empty());
  EXPECT_TRUE(stages.valid.empty());
}

TEST(CloudFilter, DebugStagesSplitTheCroppedCloudIntoGroundAndBand) {
  syn::Scan scan = syn::render(syn::defaultScene(32, 512));
  CloudFilter filter;
  Cloud obstacles, flat;
  FilterStages stages;
  filter.filter(scan.cloud, sensorMount(), obstacles, flat, &stages);
  EXPECT_EQ(stages.valid.size(), filter.counts().valid);
  EXPECT_EQ(stages.cropped.size(), filter.counts().cropped);
  EXPECT_GT(stages.ground.size(), 1000u);
  EXPECT_LE(stages.ground.size() + stages.obstacles.size(), stages.cropped.size());
  for (const auto& p : stages.ground.points) EXPECT_LT(std::abs(p.z), 0.2f);  // flat ground at z = 0
}

TEST(CloudFilter, VoxelGridKeepsTheNearestPointOfEachVoxel) {
  // Two returns in one 5 cm voxel of a tall post at 3 m: the nearer survives.
  Cloud c;
  for (int k = 0; k < 10; ++k) c.push_back(pcl::PointXYZ(3.01f, 0.01f, 0.3f + 0.1f * k));
  for (int k = 0; k < 10; ++k) c.push_back(pcl::PointXYZ(3.04f, 0.01f, 0.3f + 0.1f * k));
  CloudFilterParams p;
  p.outlier_removal = false;
  CloudFilter filter(p);
  Cloud obstacles, flat;
  filter.filter(c, Eigen::Isometry3f::Identity(), obstacles, flat);
  ASSERT_EQ(flat.size(), 1u);
  EXPECT_FLOAT_EQ(flat.points[0].x, 3.01f);
  EXPECT_FLOAT_EQ(flat.points[0].z, 0.f);
  EXPECT_EQ(obstacles.size(), 10u);
}

TEST(CloudFilter, ReturnsInTheBodyPaddingAreKeptApartAsTooCloseNotDropped) {
  // A low box's vertical edge (up to 0.55 m, under the body box's top) 3 cm past the
  // footprint's front, in the 10 cm padding; a return inside the bare footprint (the
  // robot's own) and ground in the padding: only the edge is a too-close obstacle, and
  // /scan reads it -inf, not +inf (an empty bin: a free ray, cleared through the box).
  CloudFilterParams p;
  p.outlier_removal = false;
  CloudFilter filter(p);
  Cloud c;  // sensor frame, 0.5 m above base_link
  for (int k = 0; k < 8; ++k) c.push_back(pcl::PointXYZ(0.43f, 0.0f, -0.3f + 0.05f * k));  // z 0.2-0.55
  c.push_back(pcl::PointXYZ(0.2f, 0.3f, -0.2f));                                           // self, z 0.3
  for (int k = 0; k < 8; ++k) c.push_back(pcl::PointXYZ(-0.45f, -0.3f + 0.08f * k, -0.5f));  // ground
  for (int k = 0; k < 20; ++k) c.push_back(pcl::PointXYZ(3.f, -1.f + 0.1f * k, -0.5f));      // ground ahead
  Cloud obstacles, flat;
  filter.filter(c, sensorMount(), obstacles, flat);
  EXPECT_TRUE(obstacles.empty());
  ASSERT_EQ(filter.nearBand().size(), 8u);
  for (const auto& q : filter.nearBand().points) EXPECT_FLOAT_EQ(q.x, 0.43f);
  ScanParams sp;
  std::vector<float> r;
  binScan(filter.band(), sp, r);
  markTooClose(filter.nearBand(), sp, r);
  const int ahead = sp.size() / 2;  // bearing 0
  EXPECT_TRUE(std::isinf(r[ahead]) && r[ahead] < 0.f);
  int too_close = 0;
  for (float v : r) too_close += std::isinf(v) && v < 0.f;
  EXPECT_EQ(too_close, 1);
  EXPECT_TRUE(inBodyPadding(p, 0.45f, 0.f, 0.2f));
  EXPECT_FALSE(inBodyPadding(p, 0.35f, 0.f, 0.2f));  // the bare footprint
  EXPECT_FALSE(inBodyPadding(p, 0.55f, 0.f, 0.2f));  // outside the padding
}

TEST(ScanBinner, MatchesABruteForceReferenceWithin1cm) {
  syn::Scan scan = syn::render(syn::defaultScene(32, 512));
  CloudFilter filter;
  Cloud obstacles, flat;
  filter.filter(scan.cloud, sensorMount(), obstacles, flat);
  ScanParams sp;
  std::vector<float> ranges;
  binScan(flat, sp, ranges);
  ASSERT_EQ(static_cast<int>(ranges.size()), 360);
  // Reference: every point put in the bin of the beam nearest its bearing (the circle
  // wraps), the nearest point kept.
  std::vector<float> ref(sp.size(), std::numeric_limits<float>::infinity());
  for (const auto& q : flat.points) {
    const double a = std::atan2(double(q.y), double(q.x)), r = std::hypot(double(q.x), double(q.y));
    const int bin = static_cast<int>(std::lround((a - sp.angle_min) / sp.angle_increment)) % sp.size();
    if (bin >= 0 && bin < sp.size() && r >= sp.range_min && r <= sp.range_max) ref[bin] = std::min(ref[bin], float(r));
  }
  int seen = 0;
  for (int i = 0; i < sp.size(); ++i) {
    if (std::isinf(ref[i])) {
      EXPECT_TRUE(std::isinf(ranges[i])) << i;
    } else {
      EXPECT_NEAR(ranges[i], ref[i], 0.01) << i;
      ++seen;
    }
  }
  EXPECT_GT(seen, 350);  // the yard's walls surround the robot: every bin sees one
}

TEST(ScanBinner, AReturnGoesToTheBeamNearestItsBearing) {
  // Beam i is read at angle_min + i * increment: a return 0.4 deg off beam 180 (bearing 0)
  // belongs to it, not to the bin whose lower edge it passed (the old half-degree shift).
  ScanParams sp;
  const double deg = M_PI / 180.0;
  auto at = [](double bearing) {
    pcl::PointCloud<pcl::PointXYZ> c;
    c.push_back(pcl::PointXYZ(float(5.0 * std::cos(bearing)), float(5.0 * std::sin(bearing)), 0.f));
    return c;
  };
  std::vector<float> r;
  const int n = sp.size();
  const std::vector<std::pair<double, int>> cases = {
      {0.4 * deg, 180}, {-0.4 * deg, 180}, {0.6 * deg, 181}, {-0.6 * deg, 179},
      {179.7 * deg, 0}, {-179.7 * deg, 0}, {-178.6 * deg, 1}, {179.4 * deg, 359}};
  for (const auto& [bearing, beam] : cases) {
    binScan(at(bearing), sp, r);
    ASSERT_EQ(static_cast<int>(r.size()), n);
    for (int i = 0; i < n; ++i) EXPECT_EQ(std::isfinite(r[i]), i == beam) << bearing / deg << " deg, bin " << i;
    EXPECT_EQ(bearingBin(sp, n, bearing), beam);
  }
  ScanParams half;                 // a half circle ahead: no wrap, beams -90..+89 deg
  half.angle_min = -M_PI / 2;
  half.angle_max = M_PI / 2;
  const int m = half.size();
  EXPECT_EQ(bearingBin(half, m, -90.4 * deg), 0);
  EXPECT_EQ(bearingBin(half, m, -90.6 * deg), -1);
  EXPECT_EQ(bearingBin(half, m, 89.4 * deg), m - 1);
  EXPECT_EQ(bearingBin(half, m, 89.6 * deg), -1);
  EXPECT_EQ(bearingBin(sp, n, std::nan("")), -1);
}

TEST(ScanBinner, AWallNearbyFillsEveryBinItSpans) {
  // A box face 1.0 m ahead spans 60 one-degree bins (1.7 cm each at that range). Binned
  // from the filter's band every one reads ~1 m; binned from the 5 cm flat grid a third of
  // them read +inf (free), and the costmap's ray through such a bin clears the face.
  syn::Scene scene = syn::defaultScene(32, 512);
  scene.boxes = {syn::Box{{1.0f, -0.6f, 0.f}, {1.5f, 0.6f, 1.5f}}};
  const syn::Scan scan = syn::render(scene);
  CloudFilter filter;
  Cloud obstacles, flat;
  filter.filter(scan.cloud, sensorMount(), obstacles, flat);
  ScanParams sp;
  std::vector<float> from_band, from_flat;
  binScan(filter.band(), sp, from_band);
  binScan(flat, sp, from_flat);
  int spanned = 0, band_empty = 0, flat_empty = 0;
  for (int i = 0; i < sp.size(); ++i) {
    const double a = sp.angle_min + (i + 0.5) * sp.angle_increment;
    if (std::abs(std::tan(a)) > 0.55 || std::cos(a) <= 0.0) continue;  // bins well inside the face
    ++spanned;
    band_empty += !(from_band[i] < 1.2f);
    flat_empty += !(from_flat[i] < 1.2f);
    EXPECT_NEAR(from_band[i], 1.0 / std::cos(a), 0.06) << "bin " << i;
  }
  EXPECT_GE(spanned, 55);
  EXPECT_EQ(band_empty, 0);
  EXPECT_GT(flat_empty, 5) << "the flat grid no longer drops bins: this test shows nothing";
}

TEST(ScanBinner, EmptyBinsAreInfOrRangeMaxPlusEpsilon) {
  Cloud c;
  c.push_back(pcl::PointXYZ(2.f, 0.f, 0.f));
  c.push_back(pcl::PointXYZ(0.1f, 0.f, 0.f));  // nearer than range_min: ignored
  ScanParams sp;
  sp.angle_min = -0.5;
  sp.angle_max = 0.5;
  sp.angle_increment = 0.1;
  std::vector<float> r;
  binScan(c, sp, r);
  ASSERT_EQ(r.size(), 10u);
  EXPECT_FLOAT_EQ(r[5], 2.f);
  EXPECT_TRUE(std::isinf(r[0]));
  sp.use_inf = false;
  binScan(c, sp, r);
  EXPECT_FLOAT_EQ(r[0], float(sp.range_max + sp.inf_epsilon));
}

TEST(CloudIo, ReadsOusterLayoutMarksZeroRangeAndRefusesMissingFields) {
  sensor_msgs::PointCloud2 msg;
  msg.height = 2;
  msg.width = 3;
  const char* names[] = {"x", "y", "z", "intensity"};
  for (int i = 0; i < 4; ++i) {
    sensor_msgs::PointField f;
    f.name = names[i];
    f.offset = 4 * i;
    f.datatype = sensor_msgs::PointField::FLOAT32;
    f.count = 1;
    msg.fields.push_back(f);
  }
  sensor_msgs::PointField fr;
  fr.name = "range";
  fr.offset = 16;
  fr.datatype = sensor_msgs::PointField::UINT32;
  fr.count = 1;
  msg.fields.push_back(fr);
  msg.point_step = 20;
  msg.row_step = 60;
  msg.data.assign(120, 0);
  for (int k = 0; k < 6; ++k) {
    const float xyz[3] = {1.f + k, 2.f, 3.f};
    const uint32_t range = k == 4 ? 0 : 1000;
    std::memcpy(&msg.data[20 * k], xyz, 12);
    std::memcpy(&msg.data[20 * k + 16], &range, 4);
  }
  Cloud c;
  std::string why;
  ASSERT_TRUE(readCloud(msg, c, why)) << why;
  EXPECT_EQ(c.width, 3u);
  EXPECT_EQ(c.height, 2u);
  EXPECT_FLOAT_EQ(c.points[5].x, 6.f);
  EXPECT_TRUE(std::isnan(c.points[4].x));

  sensor_msgs::PointCloud2 out;
  writeCloud(c, msg.header, out);
  EXPECT_EQ(out.width, 6u);
  EXPECT_EQ(out.data.size(), 72u);

  msg.fields.erase(msg.fields.begin() + 2);  // no z
  EXPECT_FALSE(readCloud(msg, c, why));
  EXPECT_NE(why.find("z"), std::string::npos);
  msg.data.resize(10);  // truncated buffer
  msg.fields = out.fields;
  EXPECT_FALSE(readCloud(msg, c, why));
}

TEST(CloudIo, RandomMalformedMessagesAreRefusedOrReadNeverOverrun) {
  std::mt19937 rng(5);
  auto u = [&](uint32_t n) { return static_cast<uint32_t>(rng() % n); };
  CloudFilter filter;
  for (int it = 0; it < 2000; ++it) {
    sensor_msgs::PointCloud2 msg;
    msg.height = u(4);
    msg.width = u(40);
    msg.point_step = u(64);
    msg.row_step = u(2) ? msg.point_step * msg.width : u(3000);
    const char* names[] = {"x", "y", "z", "range"};
    for (const char* n : names) {
      if (u(8) == 0) continue;  // sometimes a field is missing
      sensor_msgs::PointField f;
      f.name = n;
      f.offset = u(70);
      f.datatype = static_cast<uint8_t>(u(2) ? sensor_msgs::PointField::FLOAT32 : 1 + u(8));
      f.count = 1;
      msg.fields.push_back(f);
    }
    msg.data.resize(u(2) ? static_cast<std::size_t>(msg.row_step) * msg.height : u(5000));
    for (auto& b : msg.data) b = static_cast<uint8_t>(rng());
    Cloud c, obstacles, flat;
    std::string why;
    if (readCloud(msg, c, why)) {
      EXPECT_EQ(c.size(), static_cast<std::size_t>(msg.width) * msg.height);
      filter.filter(c, sensorMount(), obstacles, flat);  // random bytes: NaN, inf, huge values
      for (const auto& p : flat.points) EXPECT_TRUE(std::isfinite(p.x) && std::isfinite(p.y));
    } else {
      EXPECT_FALSE(why.empty());
    }
  }
}

// A ramp that starts ahead of the robot: one ground plane plus local minima leaked 15 % of
// /points_2d here (12 deg, 5 m ahead); the terrain trace (TerrainTracer) follows it. What
// still leaks (0.51 %) are ground returns at the walls' feet where the ramp meets them.
TEST(CloudFilter, FollowsARampThatStartsAhead) {
  syn::Scene scene = syn::defaultScene(32, 512);
  scene.ramp_deg = 12.f;
  scene.ramp_start = 5.f;
  scene.wall_height = 5.f;  // walls still stand above the ramp's top
  syn::Scan scan = syn::render(scene);
  CloudFilter filter;
  Cloud obstacles, flat;
  filter.filter(scan.cloud, sensorMount(), obstacles, flat);
  const Figures f = score(scan, sensorMount(), filter.params(), obstacles, flat);
  EXPECT_GE(f.kept, 0.99);
  EXPECT_LE(f.leak, 0.006);
}
