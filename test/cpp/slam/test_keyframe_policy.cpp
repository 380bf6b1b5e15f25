// gmapping's update rule: a keyframe when odometry moved linearUpdate, turned angularUpdate,
// or temporalUpdate seconds passed; the first scan always.
#include <gtest/gtest.h>

#include "coverage_nav/localizer/testing/synthetic.hpp"
#include "coverage_nav/slam/slam.hpp"

using namespace coverage_nav::slam;
using coverage_nav::localizer::synthetic::makeRoom;
using coverage_nav::localizer::synthetic::simulateScan;

TEST(KeyframePolicy, MovesTurnsAndTime) {
  UpdatePolicy p;
  p.linear_update = 0.5;
  p.angular_update = 0.3;
  p.temporal_update = 2.0;
  KeyframePolicy policy(p);
  EXPECT_TRUE(policy.due(Pose2D{}, 0.0));
  policy.accepted(Pose2D{}, 0.0);
  EXPECT_FALSE(policy.due(Pose2D{0.3, 0.3, 0.2}, 1.0));
  EXPECT_TRUE(policy.due(Pose2D{0.4, 0.3, 0.0}, 1.0));   // 0.5 m
  EXPECT_TRUE(policy.due(Pose2D{0.0, 0.0, -0.31}, 1.0)); // 0.31 rad
  EXPECT_TRUE(policy.due(Pose2D{}, 2.01));               // 2 s
  EXPECT_FALSE(policy.due(Pose2D{}, -5.0));              // a clock gone back is no time
  p.temporal_update = -1.0;
  KeyframePolicy no_time(p);
  no_time.accepted(Pose2D{}, 0.0);
  EXPECT_FALSE(no_time.due(Pose2D{}, 1e6));
}

TEST(KeyframePolicy, SlamMakesKeyframesOnlyWhenDue) {
  const auto room = makeRoom(12.0, 10.0, 0.05);
  std::mt19937_64 rng(1);
  SlamParams params;
  params.update.linear_update = 0.45;  // off the 0.1 m grid of the steps: no rounding ties
  params.update.angular_update = 0.35;
  params.initial_pose = {3.0, 2.0, 0.0};  // clear of makeRoom's boxes
  Slam slam(params);
  int processed = 0;
  // 2 m straight in 0.1 m steps, then a turn on the spot in 0.1 rad steps.
  for (int i = 0; i <= 20; ++i) {
    const Pose2D truth{3.0 + 0.1 * i, 2.0, 0.0};
    const auto r = slam.addScan(Pose2D{0.1 * i, 0.0, 0.0},
                                simulateScan(room, truth, 360, 35.0, 0.01, rng), 0.1 * i);
    ASSERT_NE(r.outcome, ScanOutcome::kRefused) << r.reason;
    processed += r.outcome == ScanOutcome::kProcessed;
  }
  EXPECT_EQ(processed, 5);  // at 0, 0.5, 1.0, 1.5, 2.0 m
  for (int i = 1; i <= 8; ++i) {
    const Pose2D truth{5.0, 2.0, 0.1 * i};
    const auto r = slam.addScan(Pose2D{2.0, 0.0, 0.1 * i},
                                simulateScan(room, truth, 360, 35.0, 0.01, rng), 2.0 + 0.1 * i);
    processed += r.outcome == ScanOutcome::kProcessed;
  }
  EXPECT_EQ(processed, 7);  // at 0.4 and 0.8 rad
  EXPECT_EQ(slam.keyframeCount(), 7u);
  EXPECT_NEAR(slam.pose().x, 5.0, 0.02);
  EXPECT_NEAR(slam.pose().yaw, 0.8, 0.01);
}
