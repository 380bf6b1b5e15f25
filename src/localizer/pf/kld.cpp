#include "coverage_nav/localizer/pf/kld.hpp"

#include <algorithm>
#include <cmath>

namespace coverage_nav {
namespace localizer {

int kldSampleBound(int bins, double kld_err, double kld_z) {
  if (bins <= 1) return 1;
  const double k = bins - 1;
  const double b = 2.0 / (9.0 * k);
  const double x = 1.0 - b + std::sqrt(b) * kld_z;
  return static_cast<int>(std::ceil(k / (2.0 * kld_err) * x * x * x));
}

namespace {
constexpr int64_t kFieldBits = 21;
constexpr int64_t kFieldMask = (int64_t(1) << kFieldBits) - 1;
constexpr int64_t kFieldOffset = int64_t(1) << (kFieldBits - 1);  // signed cells -> unsigned
}  // namespace

int PoseBinning::yawBins() const {
  return std::max(1, static_cast<int>(std::round(2.0 * M_PI / yaw)));
}

int64_t PoseBinning::pack(int64_t ix, int64_t iy, int64_t iyaw) {
  return (((ix + kFieldOffset) & kFieldMask) << (2 * kFieldBits)) |
         (((iy + kFieldOffset) & kFieldMask) << kFieldBits) | (iyaw & kFieldMask);
}

void PoseBinning::unpack(int64_t key, int64_t& ix, int64_t& iy, int64_t& iyaw) {
  ix = ((key >> (2 * kFieldBits)) & kFieldMask) - kFieldOffset;
  iy = ((key >> kFieldBits) & kFieldMask) - kFieldOffset;
  iyaw = key & kFieldMask;
}

int64_t PoseBinning::key(const Pose2D& p) const {
  const int n = yawBins();
  const int64_t ix = static_cast<int64_t>(std::floor(p.x / xy));
  const int64_t iy = static_cast<int64_t>(std::floor(p.y / xy));
  int64_t it = static_cast<int64_t>(std::floor((normalizeAngle(p.yaw) + M_PI) / (2.0 * M_PI) * n));
  it = ((it % n) + n) % n;
  return pack(ix, iy, it);
}

}  // namespace localizer
}  // namespace coverage_nav
