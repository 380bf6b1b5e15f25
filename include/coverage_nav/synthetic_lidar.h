// A small raycast lidar scene for the tests and the benchmark (not for the simulator): flat
// ground, the walls of a rectangular yard, box obstacles, dust and self-hits, with a label
// and the true height above the ground of every return.
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <vector>

#include <Eigen/Core>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

namespace coverage_nav {
namespace synthetic {

enum Label : uint8_t { kGround = 0, kWall = 1, kObstacle = 2, kSelf = 3, kOutlier = 4, kNone = 255 };

struct Box {
  Eigen::Vector3f min, max;  ///< m, axis-aligned, in the ground frame (z = 0 is the ground)
};

struct Scene {
  int channels = 32, columns = 512;
  float sensor_height = 0.5f;                   ///< m, sensor above the ground (and base_link)
  float fov_min = -45.f, fov_max = 45.f;        ///< deg, beam elevations
  float min_range = 0.3f, max_range = 35.f;     ///< m
  Eigen::Vector2f yard_min{-12.f, -9.f}, yard_max{14.f, 10.f};  ///< m, inner faces of the walls
  float wall_height = 2.f;                      ///< m
  std::vector<Box> boxes;                       ///< obstacles
  Box body{{-0.4f, -0.42f, 0.f}, {0.4f, 0.42f, 0.37f}};  ///< the robot's body
  float range_noise = 0.015f;   ///< m, 1 sigma
  float dust_rate = 0.002f;     ///< 1, per beam
  float dust_max_range = 4.f;   ///< m
  float self_hit_rate = 0.02f;  ///< 1, per beam that hits the body
  uint32_t seed = 1;
  /// Optional ramp: for x > ramp_start the ground rises with slope tan(ramp_deg) (0: flat).
  float ramp_start = 5.f;  ///< m
  float ramp_deg = 0.f;    ///< deg

  /// Optional terrain z = terrain(x, y) in place of the flat ground and the ramp (slopes,
  /// berms, drop-offs); cast by marching each ray in terrain_step steps, then bisection.
  std::function<float(float, float)> terrain;
  float terrain_step = 0.02f;  ///< m, along the ray: finer than the narrowest feature

  /// Ground height at (x, y).
  float groundAt(float x, float y) const {
    if (terrain) return terrain(x, y);
    return ramp_deg > 0.f && x > ramp_start ? (x - ramp_start) * std::tan(ramp_deg * float(M_PI) / 180.f) : 0.f;
  }
};

/// A scene with a few boxes and a person-sized column, as the tests use it.
Scene defaultScene(int channels, int columns);

struct Scan {
  pcl::PointCloud<pcl::PointXYZ> cloud;  ///< sensor frame, organized channels x columns, NaN = none
  std::vector<uint8_t> label;            ///< per point
  std::vector<float> height;             ///< per point: true height above the ground below it, m
};

/// Raycasts the scene from the sensor (level, at sensor_height above the origin).
Scan render(const Scene& scene);

/// Rotates every point about the sensor origin (a tilted robot or a slope).
void rotate(Scan& scan, const Eigen::Matrix3f& rotation);

}  // namespace synthetic
}  // namespace coverage_nav
