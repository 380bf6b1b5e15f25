// move_base state machine with a scripted backend: success, bad goals, stale data,
// recoveries in order, and cancel / new goal honoured at once, recovery included.
#include <gtest/gtest.h>

#include <deque>

#include "coverage_nav/navigation/move_base_core.hpp"

using namespace coverage_nav::nav;
using Outcome = MoveBaseCore::Outcome;
using State = MoveBaseCore::State;

namespace {

class FakeBackend : public NavBackend {
 public:
  bool is_current = true;
  PlanResult plan_result = PlanResult::Ok;
  std::string plan_why;
  std::deque<ControlResult> controls;  // scripted; empty: Ok
  ControlResult control_default = ControlResult::Ok;
  int plans = 0;
  std::vector<double> cleared;
  Pose2D pose;

  bool current(std::string& why) override {
    if (!is_current) why = "sensor data out of date";
    return is_current;
  }
  PlanResult makePlan(const Pose2D& goal, Path2D& plan, std::string& why) override {
    ++plans;
    why = plan_why;
    if (plan_result == PlanResult::Ok) plan = {pose, goal};
    return plan_result;
  }
  void setPlan(const Path2D&) override {}
  ControlResult computeVelocity(Twist2D& cmd) override {
    cmd = {0.5, 0.1};
    if (controls.empty()) return control_default;
    const ControlResult r = controls.front();
    controls.pop_front();
    return r;
  }
  Pose2D robotPose() override { return pose; }
  RecoveryContext recoveryContext() override {
    RecoveryContext c;
    c.pose = pose;
    c.blocked = [](const Pose2D&) { return false; };
    c.clear_costmaps = [this](double d) { cleared.push_back(d); };
    return c;
  }
};

struct Fixture : ::testing::Test {
  FakeBackend backend;
  MoveBaseParams params;
  std::unique_ptr<MoveBaseCore> core;
  void SetUp() override { build(); }
  void build() {
    core = std::make_unique<MoveBaseCore>(params, backend);
    core->addRecovery(std::make_unique<ClearCostmapRecovery>("conservative_reset", 3.0));
    core->addRecovery(std::make_unique<ClearCostmapRecovery>("aggressive_reset", 2.32));
    core->addRecovery(std::make_unique<RotateRecovery>("rotate_recovery", 1.0, 2.0));
    core->addRecovery(std::make_unique<BackUpRecovery>("backup_recovery", 0.5, 0.2));
  }
  // Cycles at 10 Hz from t until the outcome is set or n cycles pass.
  MoveBaseCore::Output run(double& t, int n) {
    MoveBaseCore::Output out;
    for (int i = 0; i < n && out.outcome == Outcome::None; ++i, t += 0.1) out = core->cycle(t);
    return out;
  }
};

}  // namespace

TEST_F(Fixture, PlansDrivesAndSucceedsWithAZeroCommand) {
  core->setGoal({5, 0, 0}, 0.0);
  auto out = core->cycle(0.0);
  EXPECT_EQ(core->state(), State::Controlling);
  EXPECT_TRUE(out.publish);
  EXPECT_DOUBLE_EQ(out.cmd.v, 0.5);
  backend.controls = {NavBackend::ControlResult::GoalReached};
  out = core->cycle(0.1);
  EXPECT_EQ(out.outcome, Outcome::Succeeded);
  EXPECT_TRUE(out.publish);
  EXPECT_EQ(out.cmd.v, 0.0);
  EXPECT_EQ(out.cmd.w, 0.0);
  EXPECT_FALSE(core->active());
}

TEST_F(Fixture, InvalidGoalAbortsAtOnceWithTheReason) {
  backend.plan_result = NavBackend::PlanResult::Invalid;
  backend.plan_why = "the goal lies in an obstacle";
  core->setGoal({5, 0, 0}, 0.0);
  const auto out = core->cycle(0.0);
  EXPECT_EQ(out.outcome, Outcome::Aborted);
  EXPECT_EQ(out.text, "the goal lies in an obstacle");
  EXPECT_TRUE(out.publish);
  EXPECT_EQ(out.cmd.v, 0.0);
}

TEST_F(Fixture, StaleSensorDataStopsTheRobotButKeepsTheGoal) {
  core->setGoal({5, 0, 0}, 0.0);
  core->cycle(0.0);
  backend.is_current = false;
  double t = 0.1;
  for (int i = 0; i < 50; ++i, t += 0.1) {
    const auto out = core->cycle(t);
    ASSERT_TRUE(out.publish);
    ASSERT_EQ(out.cmd.v, 0.0);
    ASSERT_EQ(out.outcome, Outcome::None);
  }
  backend.is_current = true;
  const auto out = core->cycle(t);
  EXPECT_DOUBLE_EQ(out.cmd.v, 0.5) << "drives on once data is back";
  EXPECT_EQ(core->state(), State::Controlling);
}

TEST_F(Fixture, ControllerFailureRunsRecoveriesInOrderThenAborts) {
  backend.control_default = NavBackend::ControlResult::Failed;
  core->setGoal({5, 0, 0}, 0.0);
  double t = 0.0;
  std::vector<std::string> seen;
  MoveBaseCore::Output out;
  for (int i = 0; i < 2000 && out.outcome == Outcome::None; ++i, t += 0.1) {
    out = core->cycle(t);
    backend.pose.yaw = wrapAngle(backend.pose.yaw + out.cmd.w * 0.1);  // rotation happens
    backend.pose.x += out.cmd.v * 0.1;
    const std::string r = core->recoveryName();
    if (!r.empty() && (seen.empty() || seen.back() != r)) seen.push_back(r);
  }
  EXPECT_EQ(out.outcome, Outcome::Aborted);
  EXPECT_NE(out.text.find("no valid control command"), std::string::npos) << out.text;
  // The costmap resets end within their first cycle, so they are never seen running.
  const std::vector<std::string> expected{"rotate_recovery", "backup_recovery"};
  EXPECT_EQ(seen, expected);
  EXPECT_EQ(backend.cleared, (std::vector<double>{3.0, 2.32}));
}

TEST_F(Fixture, CancelDuringRecoveryStopsAtOnce) {
  backend.control_default = NavBackend::ControlResult::Failed;
  core->setGoal({5, 0, 0}, 0.0);
  double t = 0.0;
  while (core->recoveryName() != "rotate_recovery" && t < 100) {
    core->cycle(t);
    t += 0.1;
  }
  ASSERT_EQ(core->recoveryName(), "rotate_recovery");
  const auto out = core->cancel("canceled");
  EXPECT_EQ(out.outcome, Outcome::Preempted);
  EXPECT_TRUE(out.publish);
  EXPECT_EQ(out.cmd.w, 0.0);
  EXPECT_FALSE(core->active());
  EXPECT_FALSE(core->cycle(t).publish) << "idle: nothing more is sent";
}

TEST_F(Fixture, NewGoalDuringRecoveryPlansInTheNextCycle) {
  backend.control_default = NavBackend::ControlResult::Failed;
  core->setGoal({5, 0, 0}, 0.0);
  double t = 0.0;
  while (core->recoveryName() != "rotate_recovery" && t < 100) {
    core->cycle(t);
    t += 0.1;
  }
  backend.control_default = NavBackend::ControlResult::Ok;
  const int plans = backend.plans;
  core->setGoal({1, 1, 0}, t);
  const auto out = core->cycle(t);
  EXPECT_EQ(backend.plans, plans + 1);
  EXPECT_EQ(core->state(), State::Controlling);
  EXPECT_DOUBLE_EQ(out.cmd.v, 0.5);
}

TEST_F(Fixture, PlannerPatienceLeadsToRecoveryThenAbort) {
  backend.plan_result = NavBackend::PlanResult::Retry;
  backend.plan_why = "no path to the goal";
  core->setGoal({5, 0, 0}, 0.0);
  double t = 0.0;
  auto out = run(t, 10);
  EXPECT_EQ(out.outcome, Outcome::None);
  EXPECT_EQ(out.cmd.v, 0.0);
  out = run(t, 3000);
  EXPECT_EQ(out.outcome, Outcome::Aborted);
  EXPECT_NE(out.text.find("no valid plan"), std::string::npos) << out.text;
  EXPECT_GT(t, 4 * params.planner_patience) << "each recovery got its own patience";
}

TEST_F(Fixture, OscillationTimeoutTriggersRecovery) {
  params.oscillation_timeout = 2.0;
  build();
  core->setGoal({5, 0, 0}, 0.0);
  double t = 0.0;
  run(t, 25);  // the fake robot never moves
  EXPECT_EQ(backend.cleared.size(), 1u);
}
