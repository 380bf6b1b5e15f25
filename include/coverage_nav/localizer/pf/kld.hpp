// KLD-sampling (Fox, "Adapting the Sample Size in Particle Filters Through KLD-Sampling",
// IJRR 2003): how many samples keep the KL divergence between the sample-based and the
// true posterior below kld_err with probability given by the normal quantile kld_z.
#pragma once

#include <cstdint>
#include <unordered_set>

#include "coverage_nav/localizer/pose2d.hpp"

namespace coverage_nav {
namespace localizer {

/// Sample count for a posterior that occupies `bins` histogram bins (Fox 2003, eq. 11,
/// Wilson-Hilferty approximation of the chi-square quantile).
/// @param kld_err epsilon, the allowed KL divergence
/// @param kld_z   upper standard-normal quantile z_{1-delta} (amcl's kld_z)
int kldSampleBound(int bins, double kld_err, double kld_z);

/// The x-y-yaw histogram over which KLD-sampling and clustering count occupied bins.
struct PoseBinning {
  double xy = 0.5;          ///< m, bin side
  double yaw = M_PI / 18;   ///< rad, bin width (10 degrees)

  int yawBins() const;
  /// Packs the bin of `p` into one key; neighbours differ by one in a field.
  int64_t key(const Pose2D& p) const;
  static int64_t pack(int64_t ix, int64_t iy, int64_t iyaw);
  static void unpack(int64_t key, int64_t& ix, int64_t& iy, int64_t& iyaw);
};

/// Counts the distinct bins seen so far.
class BinCounter {
 public:
  explicit BinCounter(const PoseBinning& binning) : binning_(binning) {}
  void add(const Pose2D& p) { bins_.insert(binning_.key(p)); }
  int count() const { return static_cast<int>(bins_.size()); }
  void clear() { bins_.clear(); }

 private:
  PoseBinning binning_;
  std::unordered_set<int64_t> bins_;
};

}  // namespace localizer
}  // namespace coverage_nav
