#include "coverage_nav/localizer/ros/node_params.hpp"

namespace coverage_nav {
namespace localizer {

namespace {

template <class T>
void read(const ros::NodeHandle& nh, const std::string& name, T& value) {
  nh.param(name, value, value);
}

}  // namespace

NodeParams loadNodeParams(const ros::NodeHandle& nh) {
  NodeParams p;
  LocalizerParams& f = p.filter;
  read(nh, "min_particles", f.filter.min_particles);
  read(nh, "max_particles", f.filter.max_particles);
  read(nh, "kld_err", f.filter.kld_err);
  read(nh, "kld_z", f.filter.kld_z);
  read(nh, "recovery_alpha_slow", f.filter.alpha_slow);
  read(nh, "recovery_alpha_fast", f.filter.alpha_fast);
  read(nh, "min_effective_fraction", f.filter.min_effective_fraction);
  read(nh, "odom_alpha1", f.odom.alpha1);
  read(nh, "odom_alpha2", f.odom.alpha2);
  read(nh, "odom_alpha3", f.odom.alpha3);
  read(nh, "odom_alpha4", f.odom.alpha4);
  read(nh, "laser_z_hit", f.laser.z_hit);
  read(nh, "laser_z_rand", f.laser.z_rand);
  read(nh, "laser_sigma_hit", f.laser.sigma_hit);
  read(nh, "laser_max_beams", f.laser.max_beams);
  read(nh, "laser_min_range", f.laser.range_min);
  read(nh, "laser_max_range", f.laser.range_max);
  read(nh, "laser_likelihood_max_dist", f.laser_likelihood_max_dist);
  read(nh, "update_min_d", f.update_min_d);
  read(nh, "update_min_a", f.update_min_a);
  read(nh, "resample_interval", f.resample_interval);
  read(nh, "recovery_candidates", f.recovery_candidates);
  int seed = static_cast<int>(f.seed);
  read(nh, "seed", seed);
  f.seed = static_cast<uint64_t>(seed);
  read(nh, "global_frame_id", p.global_frame_id);
  read(nh, "odom_frame_id", p.odom_frame_id);
  read(nh, "base_frame_id", p.base_frame_id);
  read(nh, "transform_tolerance", p.transform_tolerance);
  read(nh, "tf_broadcast", p.tf_broadcast);
  read(nh, "initial_pose_x", p.initial_pose.x);
  read(nh, "initial_pose_y", p.initial_pose.y);
  read(nh, "initial_pose_a", p.initial_pose.yaw);
  double xx = p.initial_cov(0, 0), yy = p.initial_cov(1, 1), aa = p.initial_cov(2, 2);
  read(nh, "initial_cov_xx", xx);
  read(nh, "initial_cov_yy", yy);
  read(nh, "initial_cov_aa", aa);
  p.initial_cov = Eigen::Vector3d(xx, yy, aa).asDiagonal();
  return p;
}

}  // namespace localizer
}  // namespace coverage_nav
