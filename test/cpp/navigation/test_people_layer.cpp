// People layer (people_layer.hpp): a track's predicted path is lethal ahead of it and not
// behind it, inflated like a wall; stale, left and off-grid tracks paint nothing; bad fields
// are refused by name; tracks in another frame are moved into the costmap's; move_base's
// reader knows the layer's parameters.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "coverage_nav/navigation/nav_config.hpp"
#include "coverage_nav/navigation/people_layer.hpp"
#include "panther_inflation.hpp"

using namespace coverage_nav;
using namespace coverage_nav::nav;

namespace {

// horizon 2 s, stale_after 0.5 s, margin 0.1 m, max_speed 3 m/s.
const PeopleLayerParams kParams{2.0, 0.5, 0.1, 3.0};

// A 10 x 10 m grid at 0.05 m from (0, 0): people layer, then inflation.
struct Scene {
  std::shared_ptr<PeopleLayer> people;
  std::shared_ptr<InflationLayer> infl = std::make_shared<InflationLayer>(panther());
  LayeredCostmap lc{false, false};
  explicit Scene(const PeopleLayerParams& p = kParams) : people(std::make_shared<PeopleLayer>(p)) {
    lc.addLayer(people);
    lc.addLayer(infl);
    lc.resize(200, 200, 0.05, 0.0, 0.0);
  }
  void update(double now) {
    people->setTime(now);
    lc.update(5.0, 5.0);
  }
  uint8_t at(double x, double y) const { return lc.costmap().worldCost(x, y); }
  /** Per point: lethal or not (1 / 0), in one string to compare at a glance. */
  std::string lethalAt(const std::vector<Point2D>& points) const {
    std::string out;
    for (const Point2D& p : points) out += at(p.x, p.y) == kLethal ? '1' : '0';
    return out;
  }
  int lethal() const {
    int n = 0;
    for (uint8_t c : lc.costmap().data()) n += c == kLethal;
    return n;
  }
};

// A walker at (2, 5) going +x at 1 m/s, radius 0.3, seen at t = 10 s.
MovingTrack walker(double stamp = 10.0) {
  MovingTrack t;
  t.id = 7;
  t.x = 2.0;
  t.y = 5.0;
  t.vx = 1.0;
  t.radius = 0.3;
  t.stamp = stamp;
  return t;
}

}  // namespace

TEST(PeopleLayer, ThePredictedPathAheadIsLethalNothingBehind) {
  Scene s;
  ASSERT_TRUE(s.people->setTracks({walker()}, 10.0).empty());
  s.update(10.0);
  EXPECT_EQ(s.people->paintedTracks(), 1u);
  // Path: (2, 5) -> (4, 5), swept by 0.3 + 0.1 m (+ half a cell).
  for (double x = 2.0; x <= 4.0 + 1e-9; x += 0.25) EXPECT_EQ(s.at(x, 5.0), kLethal) << x;
  EXPECT_EQ(s.at(3.0, 5.35), kLethal);
  EXPECT_NE(s.at(3.0, 5.5), kLethal);                     // beside the swept disc: inflated only
  EXPECT_GE(s.at(3.0, 5.7), kInscribed);                  // ... within the robot's inscribed radius
  EXPECT_EQ(s.at(4.5, 5.0), kInscribed);                  // beyond its end
  EXPECT_NE(s.at(1.5, 5.0), kLethal);                     // behind the walker's body
  EXPECT_LT(s.at(0.8, 5.0), kInscribed);                  // further behind: below inscribed
  EXPECT_LT(s.at(3.0, 6.6), kInscribed);
  // Area: a 2 m x 0.85 m band plus a disc of 0.425 m: ~2.27 m^2, ~907 cells.
  EXPECT_NEAR(s.lethal(), 907, 60);
}

TEST(PeopleLayer, ThePathIsPredictedToNowAndMovesOn) {
  Scene s;
  ASSERT_TRUE(s.people->setTracks({walker(10.0)}, 10.0).empty());
  s.update(10.4);  // 0.4 s on: the walker is at (2.4, 5), its path ends at (4.4, 5)
  EXPECT_EQ(s.lethalAt({{1.9, 5.0}, {2.4, 5.0}, {4.75, 5.0}, {4.95, 5.0}}), "0110");
}

TEST(PeopleLayer, StaleTracksAreClearedAndLeftOnesToo) {
  Scene s;
  s.people->setTracks({walker(10.0)}, 10.0);
  s.update(10.5);
  EXPECT_EQ(s.people->paintedTracks(), 1u);
  const int painted = s.lethal();
  EXPECT_GT(painted, 800);
  s.update(10.51);  // older than stale_after: gone, and its cells with it
  EXPECT_EQ(s.people->paintedTracks(), 0u);
  EXPECT_EQ(s.lethal(), 0);
  EXPECT_LT(s.at(3.0, 5.0), 1);

  s.people->setTracks({walker(11.0)}, 11.0);
  s.update(11.0);
  EXPECT_GT(s.lethal(), 800);
  s.people->setTracks({}, 11.1);  // the next message lacks it: it left
  s.update(11.1);
  EXPECT_EQ(s.lethal(), 0);
}

TEST(PeopleLayer, ATrackOffTheGridIsIgnored) {
  Scene s;
  MovingTrack far = walker();
  far.x = -50.0;
  far.y = 1e12;  // far enough to overflow an int cell index
  MovingTrack leaving = walker();
  leaving.x = 10.8;  // just off the right edge, walking away
  ASSERT_TRUE(s.people->setTracks({far, leaving}, 10.0).empty());
  s.update(10.0);
  EXPECT_EQ(s.people->paintedTracks(), 0u);
  EXPECT_EQ(s.lethal(), 0);
  // One that walks onto the grid from off it paints the part inside.
  MovingTrack entering = walker();
  entering.x = -1.0;
  s.people->setTracks({entering}, 10.0);
  s.update(10.0);
  EXPECT_EQ(s.people->paintedTracks(), 1u);
  EXPECT_EQ(s.at(0.5, 5.0), kLethal);
  EXPECT_NE(s.at(1.6, 5.0), kLethal);
}

TEST(PeopleLayer, BadFieldsAreRefusedByNameTheOthersKept) {
  Scene s;
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  std::vector<MovingTrack> tracks;
  const auto bad = [&](unsigned id, double MovingTrack::*field, double v) {
    MovingTrack t = walker();
    t.id = id;
    t.*field = v;
    tracks.push_back(t);
  };
  bad(1, &MovingTrack::x, nan);
  bad(2, &MovingTrack::y, inf);
  bad(3, &MovingTrack::vx, nan);
  bad(4, &MovingTrack::vy, -inf);
  bad(5, &MovingTrack::radius, nan);
  bad(6, &MovingTrack::radius, -0.2);
  bad(8, &MovingTrack::stamp, 8.0);   // 2 s old
  bad(9, &MovingTrack::stamp, 13.0);  // 3 s ahead of our clock
  MovingTrack good = walker();
  good.y = 2.0;
  tracks.push_back(good);
  const std::vector<std::string> refused = s.people->setTracks(tracks, 10.0);
  const std::vector<std::string> expected = {
      "track 1: position.x is nan", "track 2: position.y is inf", "track 3: velocity.x is nan",
      "track 4: velocity.y is -inf", "track 5: radius is nan", "track 6: radius is negative (-0.2)",
      "track 8: stamp is 2 s old (stale_after 0.5)", "track 9: stamp is 3 s in the future"};
  EXPECT_EQ(refused, expected);
  s.update(10.0);
  EXPECT_EQ(s.people->paintedTracks(), 1u);
  EXPECT_EQ(s.lethalAt({{3.0, 2.0}, {3.0, 5.0}}), "10");
}

TEST(PeopleLayer, ABogusSpeedIsCutToMaxSpeed) {
  Scene s;
  MovingTrack fast = walker();
  fast.x = 1.0;
  fast.vx = 100.0;
  s.people->setTracks({fast}, 10.0);
  s.update(10.0);
  EXPECT_EQ(s.lethalAt({{6.9, 5.0}, {7.6, 5.0}}), "10");  // 3 m/s x 2 s: to (7, 5)
}

TEST(PeopleLayer, TracksInAnotherFrameAreMovedIntoTheCostmaps) {
  Scene s;
  // The tracks' frame (map) lies at (5, 1) in ours, turned +90 deg: its +x is our +y.
  MovingTrack t = walker();
  t.x = 1.0;
  t.y = 0.0;
  s.people->setTracks({t}, 10.0, Pose2D{5.0, 1.0, M_PI / 2});
  s.update(10.0);
  // At (5, 2) in ours, walking +y: lethal up to (5, 4), not behind, not beside.
  EXPECT_EQ(s.lethalAt({{5.0, 2.0}, {5.0, 3.9}, {5.0, 1.4}, {6.0, 3.0}}), "1100");
}

TEST(PeopleLayer, ResetForgetsTheTracks) {
  Scene s;
  s.people->setTracks({walker()}, 10.0);
  s.update(10.0);
  EXPECT_GT(s.lethal(), 0);
  s.lc.resetLayers();
  s.update(10.1);
  EXPECT_EQ(s.lethal(), 0);
}

TEST(PeopleLayer, TheRollingWindowKeepsThePathFixedInTheWorld) {
  std::shared_ptr<PeopleLayer> people = std::make_shared<PeopleLayer>(kParams);
  LayeredCostmap lc(true, false);
  lc.addLayer(people);
  lc.resize(160, 160, 0.05, 0.0, 0.0);
  people->setTracks({walker()}, 10.0);
  for (double robot_x : {3.0, 3.7}) {
    people->setTime(10.0);
    lc.update(robot_x, 5.0);
    EXPECT_EQ(lc.costmap().worldCost(3.0, 5.0), kLethal) << robot_x;
    EXPECT_NE(lc.costmap().worldCost(1.5, 5.0), kLethal) << robot_x;
  }
}

// ------------------------------------------------------------------ move_base's reader

namespace {

ParamValue peopleTree(const std::vector<std::pair<std::string, ParamValue>>& extra) {
  ParamValue t = ParamValue::makeMap();
  t.set("footprint", ParamValue::makeList({ParamValue::makeList({0.4, 0.42}), ParamValue::makeList({-0.4, 0.42}),
                                           ParamValue::makeList({-0.4, -0.42}), ParamValue::makeList({0.4, -0.42})}));
  ParamValue layer = ParamValue::makeMap();
  layer.set("name", "people_layer");
  layer.set("type", "coverage_nav::PeopleLayer");
  t.set("local_costmap/plugins", ParamValue::makeList({layer}));
  for (const auto& e : extra) t.set("local_costmap/people_layer/" + e.first, e.second);
  return t;
}

}  // namespace

TEST(PeopleLayerParams, TheReaderKnowsTheLayersParameters) {
  ParamReader reader(peopleTree({{"topic", "crowd/tracks"}, {"horizon", 3.0}, {"stale_after", 0.8},
                                 {"margin", 0.0}, {"max_speed", 2.0}, {"keep_time", 0.75}}),
                     "/move_base");
  MoveBaseConfig c;
  c.local = readCostmapConfig(reader, "local_costmap", nullptr);
  ASSERT_EQ(c.local.layers.size(), 1u);
  const LayerConfig& l = c.local.layers[0];
  EXPECT_EQ(l.kind, LayerConfig::Kind::People);
  EXPECT_EQ(l.tracks_topic, "crowd/tracks");
  EXPECT_DOUBLE_EQ(l.people.horizon, 3.0);
  EXPECT_DOUBLE_EQ(l.people.stale_after, 0.8);
  EXPECT_DOUBLE_EQ(l.people.margin, 0.0);
  EXPECT_DOUBLE_EQ(l.people.max_speed, 2.0);
  // social_navigation_layers' keep_time is not ours: listed as ignored, not read.
  const std::vector<std::string> ignored = {"local_costmap/people_layer/keep_time"};
  EXPECT_EQ(reader.ignored(), ignored);
  const std::string text = describe(c);
  EXPECT_NE(text.find("local_costmap/people_layer/topic: crowd/tracks\n"), std::string::npos) << text;
  EXPECT_NE(text.find("local_costmap/people_layer/horizon: 3\n"), std::string::npos) << text;
}

TEST(PeopleLayerParams, DefaultsAndRefusals) {
  ParamReader reader(peopleTree({}), "/move_base");
  const LayerConfig l = readCostmapConfig(reader, "local_costmap", nullptr).layers[0];
  EXPECT_EQ(l.tracks_topic, "people/tracks");
  EXPECT_DOUBLE_EQ(l.people.horizon, 2.0);
  EXPECT_DOUBLE_EQ(l.people.stale_after, 0.5);
  const auto refusal = [](const std::string& name, const ParamValue& v) {
    ParamReader r(peopleTree({{name, v}}), "/move_base");
    try {
      readCostmapConfig(r, "local_costmap", nullptr);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(refusal("horizon", 0.0), "/move_base/local_costmap/people_layer: horizon must be > 0, got 0");
  EXPECT_EQ(refusal("stale_after", -1.0), "/move_base/local_costmap/people_layer: stale_after must be > 0, got -1");
  EXPECT_EQ(refusal("margin", -0.1), "/move_base/local_costmap/people_layer: margin must be >= 0, got -0.1");
  EXPECT_NE(refusal("max_speed", "fast").find("max_speed"), std::string::npos);
  // Two people layers in one costmap: refused (one subscription, one set of tracks).
  ParamValue two = peopleTree({});
  ParamValue layer = ParamValue::makeMap();
  layer.set("name", "crowd");
  layer.set("type", "coverage_nav::PeopleLayer");
  two.set("local_costmap/plugins", ParamValue::makeList({two.find("local_costmap")->find("plugins")->list[0], layer}));
  ParamReader r2(two, "/move_base");
  EXPECT_THROW(readCostmapConfig(r2, "local_costmap", nullptr), ConfigError);
}

TEST(PeopleLayerParams, APeopleLayerAboveTheInflationLayerIsWarnedOf) {
  const auto warnings = [](const std::vector<std::string>& order) {
    ParamValue t = peopleTree({});
    std::vector<ParamValue> layers;
    for (const auto& type : order) {
      ParamValue l = ParamValue::makeMap();
      l.set("name", type == "costmap_2d::InflationLayer" ? "inflation_layer" : "people_layer");
      l.set("type", type);
      layers.push_back(l);
    }
    t.set("local_costmap/plugins", ParamValue::makeList(layers));
    ParamReader r(t, "/move_base");
    readCostmapConfig(r, "local_costmap", nullptr);
    return r.warnings();
  };
  const std::vector<std::string> above = {
      "local_costmap: people_layer comes after the inflation layer: its paths are not inflated (list it before)"};
  EXPECT_EQ(warnings({"costmap_2d::InflationLayer", "coverage_nav::PeopleLayer"}), above);
  EXPECT_TRUE(warnings({"coverage_nav::PeopleLayer", "costmap_2d::InflationLayer"}).empty());
}

TEST(PeopleLayerParams, SocialNavigationLayersTypesAreNotAliases) {
  // ProxemicLayer paints a Gaussian of people's positions, not a lethal predicted path: refused.
  ParamValue t = peopleTree({});
  ParamValue layer = ParamValue::makeMap();
  layer.set("name", "social");
  layer.set("type", "social_navigation_layers::ProxemicLayer");
  t.set("local_costmap/plugins", ParamValue::makeList({layer}));
  ParamReader r(t, "/move_base");
  try {
    readCostmapConfig(r, "local_costmap", nullptr);
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    const std::string why = e.what();
    EXPECT_NE(why.find("'social_navigation_layers::ProxemicLayer' is not implemented"), std::string::npos) << why;
    EXPECT_NE(why.find("coverage_nav::PeopleLayer"), std::string::npos) << why;
  }
}
