// The localizer's parameters as amcl (ros-planning/navigation noetic) names them
// (amcl_params.hpp): amcl's defaults, the odometry models implemented (diff and diff-corrected,
// each with amcl's noise formula), refusal of the models that are not, and the one list of the
// parameters set but not used.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "coverage_nav/localizer/amcl_params.hpp"
#include "coverage_nav/localizer/sensors/odom_motion_model.hpp"

using namespace coverage_nav;
using namespace coverage_nav::localizer;

namespace {

using Entries = std::vector<std::pair<std::string, ParamValue>>;

struct Read {
  ParamReader reader;
  NodeParams params;
  explicit Read(const Entries& entries) : reader(make(entries), "/amcl"), params(readAmclParams(reader)) {}
  static ParamValue make(const Entries& entries) {
    ParamValue t = ParamValue::makeMap();
    for (const auto& e : entries) t.set(e.first, e.second);
    return t;
  }
  bool warned(const std::string& text) const {
    for (const auto& w : reader.warnings())
      if (w == text) return true;
    return false;
  }
};

std::string refusal(const Entries& entries) {
  try {
    Read r(entries);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(AmclParams, DefaultsAreAmcls) {
  const Read r({});
  const LocalizerParams& f = r.params.filter;
  EXPECT_EQ(f.filter.min_particles, 100);
  EXPECT_EQ(f.filter.max_particles, 5000);
  EXPECT_DOUBLE_EQ(f.filter.kld_err, 0.01);
  EXPECT_DOUBLE_EQ(f.filter.kld_z, 0.99);
  EXPECT_DOUBLE_EQ(f.filter.alpha_slow, 0.001);
  EXPECT_DOUBLE_EQ(f.filter.alpha_fast, 0.1);
  EXPECT_FALSE(f.odom.corrected);  // odom_model_type diff
  for (double a : {f.odom.alpha1, f.odom.alpha2, f.odom.alpha3, f.odom.alpha4}) EXPECT_DOUBLE_EQ(a, 0.2);
  EXPECT_DOUBLE_EQ(f.laser.z_hit, 0.95);
  EXPECT_DOUBLE_EQ(f.laser.z_rand, 0.05);
  EXPECT_DOUBLE_EQ(f.laser.sigma_hit, 0.2);
  EXPECT_EQ(f.laser.max_beams, 30);
  EXPECT_DOUBLE_EQ(f.laser.range_min, -1.0);
  EXPECT_DOUBLE_EQ(f.laser_likelihood_max_dist, 2.0);
  EXPECT_DOUBLE_EQ(f.update_min_d, 0.2);
  EXPECT_DOUBLE_EQ(f.update_min_a, M_PI / 6.0);
  EXPECT_EQ(f.resample_interval, 2);
  EXPECT_EQ(f.recovery_candidates, 0);                    // ours: amcl's uniform injection
  EXPECT_DOUBLE_EQ(f.filter.min_effective_fraction, 0.0);  // ours: off
  EXPECT_DOUBLE_EQ(r.params.transform_tolerance, 0.1);
  EXPECT_DOUBLE_EQ(r.params.initial_cov(0, 0), 0.25);
  EXPECT_DOUBLE_EQ(r.params.initial_cov(2, 2), (M_PI / 12) * (M_PI / 12));
  EXPECT_EQ(r.params.global_frame_id, "map");
  EXPECT_TRUE(r.reader.ignored().empty());
  EXPECT_TRUE(r.reader.warnings().empty());
}

TEST(AmclParams, DiffReadsTheAlphasAsSigmasDiffCorrectedAsVariances) {
  // amcl_odom.cpp: ODOM_MODEL_DIFF passes alpha1 rot^2 + alpha2 trans^2 as the standard
  // deviation, ODOM_MODEL_DIFF_CORRECTED its square root.
  const OdomDelta d{0.2, 1.0, -0.1};
  for (const char* model : {"diff", "diff-corrected"}) {
    const Read r({{"odom_model_type", model}, {"odom_alpha1", 0.1}, {"odom_alpha2", 0.05}, {"odom_alpha3", 0.04},
                  {"odom_alpha4", 0.02}});
    const OdomDelta s = OdomMotionModel(r.params.filter.odom).noiseStddev(d);
    const double rot1 = 0.1 * 0.04 + 0.05 * 1.0, trans = 0.04 * 1.0 + 0.02 * (0.04 + 0.01);
    const bool corrected = std::string(model) == "diff-corrected";
    EXPECT_EQ(r.params.filter.odom.corrected, corrected);
    EXPECT_NEAR(s.rot1, corrected ? std::sqrt(rot1) : rot1, 1e-12) << model;
    EXPECT_NEAR(s.trans, corrected ? std::sqrt(trans) : trans, 1e-12) << model;
  }
}

TEST(AmclParams, ModelsNotImplementedAreRefusedNamingParameterAndValue) {
  for (const char* odom : {"omni", "omni-corrected", "ackermann"}) {
    const std::string why = refusal({{"odom_model_type", odom}});
    EXPECT_NE(why.find("/amcl/odom_model_type: '" + std::string(odom) + "' is not implemented"), std::string::npos)
        << why;
  }
  for (const char* laser : {"beam", "likelihood_field_prob"}) {
    const std::string why = refusal({{"laser_model_type", laser}});
    EXPECT_NE(why.find("/amcl/laser_model_type: '" + std::string(laser) + "' is not implemented"), std::string::npos)
        << why;
  }
  EXPECT_NE(refusal({{"laser_max_beams", "many"}}).find("/amcl/laser_max_beams: must be an integer"),
            std::string::npos);
  EXPECT_EQ(refusal({{"laser_model_type", "likelihood_field"}, {"odom_model_type", "diff-corrected"}}), "");
}

TEST(AmclParams, OneWarningListsWhatAmclReadsButTheLocalizerDoesNotUse) {
  const Read r({{"odom_alpha5", 0.1},
                {"laser_z_short", 0.05},
                {"laser_z_max", 0.05},
                {"beam_skip_distance", 0.5},
                {"use_map_topic", false},
                {"do_beamskip", false},
                {"gui_publish_rate", 10.0},
                {"save_pose_rate", -1.0},
                {"force_update_after_initialpose", true},
                {"min_particles", 500},
                {"scan_topic", "scan"}});
  const std::vector<std::string> expected = {
      "beam_skip_distance",
      "gui_publish_rate (10: only -1 is implemented: the particle cloud is published at every update)",
      "laser_z_max (0.05: the beam model's; likelihood_field does not use it)",
      "laser_z_short (0.05: the beam model's; likelihood_field does not use it)",
      "odom_alpha5 (0.1: used by the omni models only)",
      "scan_topic",
      "use_map_topic (false: only true is implemented: the map comes from the (latched) map topic, no static_map "
      "call)"};
  EXPECT_EQ(r.reader.ignored(), expected);
  EXPECT_EQ(r.reader.ignoredWarning().rfind("/amcl: ignored parameters (set, but not used by this node): ", 0), 0u);
}

TEST(AmclParams, AmclsOwnCorrections) {
  const Read r({{"min_particles", 800},
                {"max_particles", 600},
                {"initial_pose_x", std::nan("")},
                {"initial_pose_y", 2.0},
                {"global_frame_id", "/map"},
                {"base_frame_id", "/base_link"}});
  EXPECT_EQ(r.params.filter.filter.max_particles, 800);
  EXPECT_TRUE(r.warned("You've set min_particles to be greater than max particles, this isn't allowed so they'll "
                       "be set to be equal."));
  EXPECT_DOUBLE_EQ(r.params.initial_pose.x, 0.0);
  EXPECT_DOUBLE_EQ(r.params.initial_pose.y, 2.0);
  EXPECT_TRUE(r.warned("ignoring NAN in initial pose X position"));
  EXPECT_EQ(r.params.global_frame_id, "map");
  EXPECT_EQ(r.params.base_frame_id, "base_link");
}

TEST(AmclParams, DescribeNamesTheEffectiveValues) {
  const std::string text = describe(Read({{"odom_model_type", "diff-corrected"}, {"min_particles", 500}}).params);
  EXPECT_NE(text.find("odom_model_type: diff-corrected\n"), std::string::npos) << text;
  EXPECT_NE(text.find("min_particles: 500\n"), std::string::npos) << text;
  EXPECT_NE(text.find("resample_interval: 2\n"), std::string::npos) << text;
}
