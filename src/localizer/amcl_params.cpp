// amcl's parameters (amcl/src/amcl_node.cpp and amcl/cfg/AMCL.cfg, noetic) for the localizer.
#include "coverage_nav/localizer/amcl_params.hpp"

#include <cmath>
#include <cstdio>

namespace coverage_nav {
namespace localizer {
namespace {

std::string stripSlash(std::string s) {  // amcl's stripSlash: frame ids without a leading '/'
  if (!s.empty() && s[0] == '/') s.erase(0, 1);
  return s;
}

// amcl ignores a NaN initial pose or covariance entry (with a warning) and keeps its default.
double initial(ParamReader& p, const std::string& name, double fallback, const char* what) {
  const ParamValue* v = p.peek(name);
  if (v && v->type == ParamValue::Type::Double && std::isnan(v->d)) {
    p.markUsed(name);
    p.warn(std::string("ignoring NAN in initial ") + what);
    return fallback;
  }
  return p.number(name, fallback);
}

}  // namespace

NodeParams readAmclParams(ParamReader& p) {
  NodeParams n;
  LocalizerParams& f = n.filter;
  ParticleFilterParams& pf = f.filter;
  pf.min_particles = p.integer("min_particles", 100);
  pf.max_particles = p.integer("max_particles", 5000);
  if (pf.min_particles > pf.max_particles) {
    p.warn("You've set min_particles to be greater than max particles, this isn't allowed so they'll be set to be "
           "equal.");
    pf.max_particles = pf.min_particles;
  }
  if (pf.min_particles < 1) throw ConfigError(p.fullName("min_particles") + ": must be >= 1");
  pf.kld_err = p.number("kld_err", 0.01);
  pf.kld_z = p.number("kld_z", 0.99);
  pf.alpha_slow = p.number("recovery_alpha_slow", 0.001);
  pf.alpha_fast = p.number("recovery_alpha_fast", 0.1);
  pf.min_effective_fraction = p.number("min_effective_fraction", 0.0);  // ours: tempering off

  const std::string odom = p.text("odom_model_type", "diff");
  if (odom == "diff") f.odom.corrected = false;
  else if (odom == "diff-corrected") f.odom.corrected = true;
  else
    throw ConfigError(p.fullName("odom_model_type") + ": '" + odom +
                      "' is not implemented here (diff, diff-corrected: a differential or skid-steer base)");
  f.odom.alpha1 = p.number("odom_alpha1", 0.2);
  f.odom.alpha2 = p.number("odom_alpha2", 0.2);
  f.odom.alpha3 = p.number("odom_alpha3", 0.2);
  f.odom.alpha4 = p.number("odom_alpha4", 0.2);
  p.note("odom_alpha5", "used by the omni models only");

  const std::string laser = p.text("laser_model_type", "likelihood_field");
  if (laser != "likelihood_field")
    throw ConfigError(p.fullName("laser_model_type") + ": '" + laser +
                      "' is not implemented here (only likelihood_field)");
  f.laser.z_hit = p.number("laser_z_hit", 0.95);
  f.laser.z_rand = p.number("laser_z_rand", 0.05);
  f.laser.sigma_hit = p.number("laser_sigma_hit", 0.2);
  f.laser.max_beams = p.integer("laser_max_beams", 30);
  f.laser.range_min = p.number("laser_min_range", -1.0);
  f.laser.range_max = p.number("laser_max_range", -1.0);
  f.laser_likelihood_max_dist = p.number("laser_likelihood_max_dist", 2.0);
  for (const char* beam : {"laser_z_short", "laser_z_max", "laser_lambda_short"})
    p.note(beam, "the beam model's; likelihood_field does not use it");

  f.update_min_d = p.number("update_min_d", 0.2);
  f.update_min_a = p.number("update_min_a", M_PI / 6.0);
  f.resample_interval = p.integer("resample_interval", 2);
  if (f.resample_interval < 1) throw ConfigError(p.fullName("resample_interval") + ": must be >= 1");
  f.recovery_candidates = p.integer("recovery_candidates", 0);  // ours: 0 is amcl's uniform injection
  f.seed = static_cast<uint64_t>(p.integer("seed", 0));          // ours

  n.global_frame_id = stripSlash(p.text("global_frame_id", "map"));
  n.odom_frame_id = stripSlash(p.text("odom_frame_id", "odom"));
  n.base_frame_id = stripSlash(p.text("base_frame_id", "base_link"));
  n.transform_tolerance = p.number("transform_tolerance", 0.1);
  n.tf_broadcast = p.flag("tf_broadcast", true);
  n.initial_pose.x = initial(p, "initial_pose_x", 0.0, "pose X position");
  n.initial_pose.y = initial(p, "initial_pose_y", 0.0, "pose Y position");
  n.initial_pose.yaw = initial(p, "initial_pose_a", 0.0, "pose Yaw");
  const double xx = initial(p, "initial_cov_xx", 0.5 * 0.5, "covariance XX");
  const double yy = initial(p, "initial_cov_yy", 0.5 * 0.5, "covariance YY");
  const double aa = initial(p, "initial_cov_aa", (M_PI / 12.0) * (M_PI / 12.0), "covariance AA");
  n.initial_cov = Eigen::Vector3d(xx, yy, aa).asDiagonal();

  // What amcl reads that is fixed here: accepted at the value the localizer implements.
  p.fixed("use_map_topic", true, "the map comes from the (latched) map topic, no static_map call");
  p.fixed("first_map_only", false, "every map received replaces the last");
  p.fixed("force_update_after_initialpose", true, "the filter always updates after an initial pose");
  p.fixed("force_update_after_set_map", false, "there is no set_map service");
  p.fixed("selective_resampling", false, "resampling every resample_interval updates");
  p.fixed("do_beamskip", false, "no beam skipping");
  p.fixed("gui_publish_rate", -1.0, "the particle cloud is published at every update");
  p.fixed("save_pose_rate", -1.0, "the pose is not saved to the parameter server");
  p.fixed("restore_defaults", false, "no dynamic reconfigure");
  return n;
}

std::string describe(const NodeParams& p) {
  const auto& f = p.filter;
  char buf[4096];
  std::snprintf(buf, sizeof(buf),
                "min_particles: %d\nmax_particles: %d\nkld_err: %.10g\nkld_z: %.10g\nrecovery_alpha_slow: %.10g\n"
                "recovery_alpha_fast: %.10g\nmin_effective_fraction: %.10g\nodom_model_type: %s\n"
                "odom_alpha1: %.10g\nodom_alpha2: %.10g\nodom_alpha3: %.10g\nodom_alpha4: %.10g\n"
                "laser_model_type: likelihood_field\nlaser_z_hit: %.10g\nlaser_z_rand: %.10g\nlaser_sigma_hit: %.10g\n"
                "laser_max_beams: %d\nlaser_min_range: %.10g\nlaser_max_range: %.10g\nlaser_likelihood_max_dist: %.10g\n"
                "update_min_d: %.10g\nupdate_min_a: %.10g\nresample_interval: %d\nrecovery_candidates: %d\nseed: %llu\n"
                "global_frame_id: %s\nodom_frame_id: %s\nbase_frame_id: %s\ntransform_tolerance: %.10g\n"
                "tf_broadcast: %d\ninitial_pose_x: %.10g\ninitial_pose_y: %.10g\ninitial_pose_a: %.10g\n"
                "initial_cov_xx: %.10g\ninitial_cov_yy: %.10g\ninitial_cov_aa: %.10g\n",
                f.filter.min_particles, f.filter.max_particles, f.filter.kld_err, f.filter.kld_z, f.filter.alpha_slow,
                f.filter.alpha_fast, f.filter.min_effective_fraction, f.odom.corrected ? "diff-corrected" : "diff",
                f.odom.alpha1, f.odom.alpha2, f.odom.alpha3, f.odom.alpha4, f.laser.z_hit, f.laser.z_rand,
                f.laser.sigma_hit, f.laser.max_beams, f.laser.range_min, f.laser.range_max,
                f.laser_likelihood_max_dist, f.update_min_d, f.update_min_a, f.resample_interval,
                f.recovery_candidates, static_cast<unsigned long long>(f.seed), p.global_frame_id.c_str(),
                p.odom_frame_id.c_str(), p.base_frame_id.c_str(), p.transform_tolerance, p.tf_broadcast,
                p.initial_pose.x, p.initial_pose.y, p.initial_pose.yaw, p.initial_cov(0, 0), p.initial_cov(1, 1),
                p.initial_cov(2, 2));
  return buf;
}

}  // namespace localizer
}  // namespace coverage_nav
