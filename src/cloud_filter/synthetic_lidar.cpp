#include "coverage_nav/synthetic_lidar.h"

#include <cmath>
#include <limits>
#include <random>

namespace coverage_nav {
namespace synthetic {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// Slab test: entry distance of the ray into the box, or inf.
float rayBox(const Eigen::Vector3f& o, const Eigen::Vector3f& d, const Box& b) {
  float t0 = 0.f, t1 = kInf;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-9f) {
      if (o[k] < b.min[k] || o[k] > b.max[k]) return kInf;
      continue;
    }
    float a = (b.min[k] - o[k]) / d[k], c = (b.max[k] - o[k]) / d[k];
    if (a > c) std::swap(a, c);
    t0 = std::max(t0, a);
    t1 = std::min(t1, c);
  }
  return t0 <= t1 && t0 > 0.f ? t0 : kInf;
}

// Exit distance of the ray through the yard's walls (inside faces), inf above them.
float rayWalls(const Eigen::Vector3f& o, const Eigen::Vector3f& d, const Scene& s) {
  float t = kInf;
  for (int k = 0; k < 2; ++k) {
    if (std::abs(d[k]) < 1e-9f) continue;
    const float face = d[k] > 0 ? s.yard_max[k] : s.yard_min[k];
    t = std::min(t, (face - o[k]) / d[k]);
  }
  return (o.z() + t * d.z()) <= s.wall_height ? t : kInf;
}

// Distance along the ray to the terrain: the first step that ends below it, refined by
// bisection to well under the range noise.
float rayTerrain(const Eigen::Vector3f& o, const Eigen::Vector3f& d, const Scene& s) {
  auto below = [&](float t) {
    const Eigen::Vector3f p = o + t * d;
    return p.z() <= s.terrain(p.x(), p.y());
  };
  for (float t = s.terrain_step; t <= s.max_range; t += s.terrain_step) {
    if (!below(t)) continue;
    float lo = t - s.terrain_step, hi = t;
    for (int k = 0; k < 12; ++k) (below(0.5f * (lo + hi)) ? hi : lo) = 0.5f * (lo + hi);
    return hi;
  }
  return kInf;
}

// Distance along the ray to the ground (flat, then the optional ramp rising along +x).
float rayGround(const Eigen::Vector3f& o, const Eigen::Vector3f& d, const Scene& s) {
  if (s.terrain) return rayTerrain(o, d, s);
  float t = kInf;
  if (d.z() < 0.f) {
    const float tf = -o.z() / d.z();
    if (s.ramp_deg <= 0.f || o.x() + tf * d.x() <= s.ramp_start) t = tf;
  }
  if (s.ramp_deg > 0.f) {  // plane z = k (x - x0) for x > x0
    const float k = std::tan(s.ramp_deg * float(M_PI) / 180.f);
    const float den = d.z() - k * d.x();
    if (std::abs(den) > 1e-9f) {
      const float tr = (k * (o.x() - s.ramp_start) - o.z()) / den;
      if (tr > 0.f && o.x() + tr * d.x() > s.ramp_start) t = std::min(t, tr);
    }
  }
  return t;
}

}  // namespace

Scene defaultScene(int channels, int columns) {
  Scene s;
  s.channels = channels;
  s.columns = columns;
  s.boxes = {{{3.f, 1.f, 0.f}, {4.f, 2.f, 1.2f}},
             {{-5.f, -3.f, 0.f}, {-4.f, -1.5f, 0.8f}},
             {{1.f, -4.f, 0.f}, {1.6f, -3.4f, 1.8f}},  // a person-sized column
             {{8.f, 5.f, 0.f}, {9.5f, 6.f, 1.0f}}};
  return s;
}

Scan render(const Scene& s) {
  Scan out;
  const int n = s.channels * s.columns;
  out.cloud.resize(n);
  out.cloud.width = s.columns;
  out.cloud.height = s.channels;
  out.cloud.is_dense = false;
  out.label.assign(n, kNone);
  out.height.assign(n, std::numeric_limits<float>::quiet_NaN());
  std::mt19937 rng(s.seed);
  std::normal_distribution<float> noise(0.f, s.range_noise);
  std::uniform_real_distribution<float> uni(0.f, 1.f);
  const Eigen::Vector3f o(0.f, 0.f, s.sensor_height);  // ground frame
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int r = 0; r < s.channels; ++r) {
    const float el = (s.fov_max - (s.fov_max - s.fov_min) * r / (s.channels - 1)) * float(M_PI) / 180.f;
    for (int c = 0; c < s.columns; ++c) {
      const float az = 2.f * float(M_PI) * c / s.columns;
      const Eigen::Vector3f d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      float t = kInf;
      uint8_t label = kNone;
      auto consider = [&](float tt, uint8_t l) {
        if (tt < t) { t = tt; label = l; }
      };
      consider(rayGround(o, d, s), kGround);
      consider(rayWalls(o, d, s), kWall);
      for (const auto& b : s.boxes) consider(rayBox(o, d, b), kObstacle);
      const float tb = rayBox(o, d, s.body);
      if (tb < t) {  // the body blocks the beam; it returns from it only sometimes
        t = uni(rng) < s.self_hit_rate ? tb : kInf;
        label = t < kInf ? kSelf : kNone;
      }
      if (uni(rng) < s.dust_rate) {
        const float td = s.min_range + uni(rng) * (s.dust_max_range - s.min_range);
        if (td < t) { t = td; label = kOutlier; }
      }
      if (t < kInf) t += noise(rng);
      auto& p = out.cloud.points[r * s.columns + c];
      const int idx = r * s.columns + c;
      if (!(t >= s.min_range && t <= s.max_range)) {
        p.x = p.y = p.z = nan;
        continue;
      }
      p.x = t * d.x();
      p.y = t * d.y();
      p.z = t * d.z();
      out.label[idx] = label;
      out.height[idx] = o.z() + p.z - s.groundAt(p.x, p.y);
    }
  }
  return out;
}

void rotate(Scan& scan, const Eigen::Matrix3f& rotation) {
  for (auto& p : scan.cloud.points) {
    const Eigen::Vector3f q = rotation * Eigen::Vector3f(p.x, p.y, p.z);
    p.x = q.x();
    p.y = q.y();
    p.z = q.z();
  }
}

}  // namespace synthetic
}  // namespace coverage_nav
