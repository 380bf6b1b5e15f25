// Odometry motion model for a differential / skid-steer base: the relative motion is
// split into rotate-translate-rotate and each part is perturbed with noise that grows
// with the motion (Probabilistic Robotics, §5.4, sample_motion_model_odometry). ROS-free.
#pragma once

#include <random>

#include "coverage_nav/localizer/pose2d.hpp"

namespace coverage_nav {
namespace localizer {

/// amcl's odom_alpha1..4. With `corrected` (amcl's diff-corrected) they are variances per
/// squared motion (stddev = sqrt(sum)); without (amcl's diff, its default) the sum itself is
/// taken as the standard deviation, as amcl_odom.cpp's ODOM_MODEL_DIFF does.
struct OdomModelParams {
  double alpha1 = 0.02;   ///< rad²/rad²: rotation noise from rotation (skid-steer slips in turns)
  double alpha2 = 0.005;  ///< rad²/m²: rotation noise from translation
  double alpha3 = 0.01;   ///< m²/m²: translation noise from translation
  double alpha4 = 0.005;  ///< m²/rad²: translation noise from rotation
  bool corrected = true;  ///< amcl's odom_model_type: true diff-corrected, false diff
};

/// A relative motion as rotate (rot1) - translate (trans) - rotate (rot2).
/// trans < 0 when the base drove backwards, so rot1 stays small when reversing.
struct OdomDelta {
  double rot1 = 0.0;   ///< rad
  double trans = 0.0;  ///< m
  double rot2 = 0.0;   ///< rad
};

class OdomMotionModel {
 public:
  explicit OdomMotionModel(const OdomModelParams& params = {}) : params_(params) {}

  const OdomModelParams& params() const { return params_; }

  /// Splits the motion from odometry pose `from` to `to`.
  static OdomDelta decompose(const Pose2D& from, const Pose2D& to);
  /// Applies a (noise-free) delta to a pose.
  static Pose2D apply(const Pose2D& pose, const OdomDelta& delta);

  /// Standard deviations (rot1, trans, rot2) of the noise the model adds to `delta`.
  OdomDelta noiseStddev(const OdomDelta& delta) const;

  /// Draws one successor of `pose` after the odometry moved by `delta`.
  template <class Rng>
  Pose2D sample(const Pose2D& pose, const OdomDelta& delta, const OdomDelta& stddev,
                Rng& rng) const {
    std::normal_distribution<double> n01(0.0, 1.0);
    OdomDelta noisy;
    noisy.rot1 = delta.rot1 + stddev.rot1 * n01(rng);
    noisy.trans = delta.trans + stddev.trans * n01(rng);
    noisy.rot2 = delta.rot2 + stddev.rot2 * n01(rng);
    return apply(pose, noisy);
  }

 private:
  OdomModelParams params_;
};

}  // namespace localizer
}  // namespace coverage_nav
