// the simulator node's timeouts with made-up time points: the action timeout and its zero and
// hold fallbacks, the robot timeout and the stall timeout, without DDS and without a clock
#include "sim_server/step_deadline.h"

#include <gtest/gtest.h>

#include <optional>
#include <string>
#include <vector>

#include "common/config/experiment.h"
#include "sim_server/sim_server.h"

namespace dcada::simserver {
namespace {

using namespace std::chrono_literals;
using protocol::Action;
using protocol::Observation;
using protocol::Outbox;
using Due = StepDeadline::Due;
using TimePoint = StepDeadline::TimePoint;

const TimePoint kT0 = TimePoint(1000s);

StepDeadline::Timeouts Timeouts(StepDeadline::Duration action) {
  StepDeadline::Timeouts t;
  t.action = action;
  t.robot = 2s;
  t.stall = 5s;
  return t;
}

TEST(StepDeadlineTest, TheActionTimeoutComesFirstThenTheRobotTimeout) {
  StepDeadline d(Timeouts(50ms), kT0);
  EXPECT_EQ(d.Check(true, kT0), Due::kNothing);
  EXPECT_EQ(d.Check(true, kT0 + 50ms - 1ns), Due::kNothing);
  EXPECT_EQ(d.Check(true, kT0 + 50ms), Due::kFallback);
  EXPECT_EQ(d.Next(true), kT0 + 50ms);
  // both passed: the robot timeout wins
  EXPECT_EQ(d.Check(true, kT0 + 2s), Due::kRobotTimeout);
  // a new step restarts both
  d.StepSent(kT0 + 60ms);
  EXPECT_EQ(d.step_sent(), kT0 + 60ms);
  EXPECT_EQ(d.Check(true, kT0 + 109ms), Due::kNothing);
  EXPECT_EQ(d.Check(true, kT0 + 110ms), Due::kFallback);
  EXPECT_EQ(d.Check(true, kT0 + 2060ms), Due::kRobotTimeout);
  // messages do not move a step's deadlines
  d.MessageReceived(kT0 + 100ms);
  EXPECT_EQ(d.Next(true), kT0 + 110ms);
}

TEST(StepDeadlineTest, AResendIsDueEveryResendIntervalUntilTheStepIsDone) {
  StepDeadline::Timeouts t = Timeouts(StepDeadline::Duration::zero());
  t.resend = 2ms;
  StepDeadline d(t, kT0);
  EXPECT_TRUE(d.has_resend());
  d.StepSent(kT0);
  EXPECT_EQ(d.Check(true, kT0 + 2ms - 1ns), Due::kNothing);
  EXPECT_EQ(d.Next(true), kT0 + 2ms);
  EXPECT_EQ(d.Check(true, kT0 + 2ms), Due::kResend);
  d.Resent(kT0 + 2ms);
  EXPECT_EQ(d.Check(true, kT0 + 3ms), Due::kNothing);
  EXPECT_EQ(d.Next(true), kT0 + 4ms);
  EXPECT_EQ(d.Check(true, kT0 + 4ms), Due::kResend);
  // the robot timeout still ends a step that never completes; between rollouts nothing resends
  EXPECT_EQ(d.Check(true, kT0 + 2s), Due::kRobotTimeout);
  EXPECT_EQ(d.Check(false, kT0 + 4ms), Due::kNothing);
  // a new step starts its own interval
  d.StepSent(kT0 + 10ms);
  EXPECT_EQ(d.Check(true, kT0 + 11ms), Due::kNothing);
  EXPECT_EQ(d.Check(true, kT0 + 12ms), Due::kResend);
}

TEST(StepDeadlineTest, WithoutAnActionTimeoutOnlyTheRobotTimeoutIsDue) {
  StepDeadline d(Timeouts(StepDeadline::Duration::zero()), kT0);
  EXPECT_FALSE(d.has_fallback());
  EXPECT_EQ(d.Check(true, kT0 + 2s - 1ns), Due::kNothing);
  EXPECT_EQ(d.Next(true), kT0 + 2s);
  EXPECT_EQ(d.Check(true, kT0 + 2s), Due::kRobotTimeout);
}

TEST(StepDeadlineTest, BetweenRolloutsOnlySilenceIsDue) {
  StepDeadline d(Timeouts(50ms), kT0);
  // no rollout: neither the action nor the robot timeout applies
  EXPECT_EQ(d.Check(false, kT0 + 3s), Due::kNothing);
  EXPECT_EQ(d.Check(false, kT0 + 5s), Due::kNothing);
  EXPECT_EQ(d.Check(false, kT0 + 5s + 1ns), Due::kStall);
  d.MessageReceived(kT0 + 4s);
  EXPECT_EQ(d.Check(false, kT0 + 5s + 1ns), Due::kNothing);
  const TimePoint next = d.Next(false);
  EXPECT_EQ(d.Check(false, next - 1ns), Due::kNothing);
  EXPECT_EQ(d.Check(false, next), Due::kStall);
}

config::Experiment Exp() {
  config::Overrides o;
  o.env = "mapping";
  o.level = "H3";
  return config::LoadExperiment(std::nullopt, o);
}

Action Act(int step, int robot, float ax, float ay) {
  Action a;
  a.batch_id = 1;
  a.rows = 1;
  a.rollout_id[0] = 1;
  a.step = step;
  a.robot = robot;
  a.a[0] = ax;
  a.a[1] = ay;
  return a;
}

std::vector<Observation> Observations(const Outbox& out) {
  std::vector<Observation> obs;
  for (const auto& m : out) obs.push_back(std::get<Observation>(m));
  return obs;
}

void ExpectSame(const std::vector<Observation>& a, const std::vector<Observation>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].step, b[i].step);
    EXPECT_EQ(a[i].robot, b[i].robot);
    EXPECT_EQ(a[i].dim, b[i].dim);
    EXPECT_EQ(a[i].values, b[i].values);  // bit for bit
  }
}

// the simulator node's time handling as the node runs it, on a clock the test moves
class FallbackTest : public ::testing::TestWithParam<bool> {
 protected:
  FallbackTest()
      : exp_(Exp()),
        sim_(exp_.env, exp_.sensors, exp_.stress),
        reference_(exp_.env, exp_.sensors, exp_.stress),
        deadline_(Timeouts(50ms), kT0) {
    protocol::RolloutStart start;
    start.rollout_id = 1;
    start.batch_id = 1;
    start.batch_id = 1;
    start.episode_seed = 77;
    start.max_steps = 20;
    start.gamma = 1.0;
    Outbox out;
    sim_.Handle(start, &out);
    reference_.Handle(start, &out);
    deadline_.StepSent(now_);
  }

  // what the node does when it wakes at `t`: the fallback step when it is due
  Due WakeAt(TimePoint t, Outbox* out) {
    now_ = t;
    const Due due = deadline_.Check(sim_.active(), now_);
    if (due == Due::kFallback) {
      sim_.StepWithFallback(GetParam(), out);
      deadline_.StepSent(now_);
    }
    return due;
  }

  config::Experiment exp_;
  SimServer sim_, reference_;
  StepDeadline deadline_;
  TimePoint now_ = kT0;
};

TEST_P(FallbackTest, AMissingActionIsZeroThenZeroOrHeld) {
  const bool hold = GetParam();
  // `other` gets the other fallback's action at step 2: the choice must make a difference
  SimServer other(exp_.env, exp_.sensors, exp_.stress);
  Outbox out, ref, alt;
  protocol::RolloutStart start;
  start.rollout_id = 1;
  start.batch_id = 1;
  start.episode_seed = 77;
  start.max_steps = 20;
  start.gamma = 1.0;
  other.Handle(start, &alt);
  const auto both = [&](const Action& a) {
    reference_.Handle(a, &ref);
    other.Handle(a, &alt);
  };
  // step 0: robot 3 is silent; at its first step zero is its fallback either way
  for (int r = 0; r < 3; ++r) {
    sim_.Handle(Act(0, r, 0.5F, -0.25F * static_cast<float>(r)), &out);
    both(Act(0, r, 0.5F, -0.25F * static_cast<float>(r)));
  }
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(WakeAt(kT0 + 49ms, &out), Due::kNothing);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(sim_.step(), 0);
  EXPECT_EQ(WakeAt(kT0 + 50ms, &out), Due::kFallback);
  both(Act(0, 3, 0.0F, 0.0F));
  ExpectSame(Observations(out), Observations(ref));
  EXPECT_EQ(sim_.step(), 1);
  EXPECT_EQ(sim_.stats().fallback_actions, 1U);
  EXPECT_EQ(deadline_.step_sent(), kT0 + 50ms);

  // step 1: robot 3 acts; step 2: robot 3 is silent again: zero, or its step-1 action
  out.clear();
  ref.clear();
  for (int r = 0; r < 4; ++r) {
    sim_.Handle(Act(1, r, 0.1F * static_cast<float>(r), 0.9F), &out);
    both(Act(1, r, 0.1F * static_cast<float>(r), 0.9F));
  }
  ExpectSame(Observations(out), Observations(ref));
  deadline_.StepSent(kT0 + 60ms);
  out.clear();
  ref.clear();
  alt.clear();
  for (int r = 0; r < 3; ++r) {
    sim_.Handle(Act(2, r, -0.3F, 0.2F), &out);
    both(Act(2, r, -0.3F, 0.2F));
  }
  EXPECT_EQ(WakeAt(kT0 + 109ms, &out), Due::kNothing);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(WakeAt(kT0 + 110ms, &out), Due::kFallback);
  const Action held = Act(2, 3, 0.3F, 0.9F);
  const Action zero = Act(2, 3, 0.0F, 0.0F);
  reference_.Handle(hold ? held : zero, &ref);
  other.Handle(hold ? zero : held, &alt);
  ExpectSame(Observations(out), Observations(ref));
  EXPECT_EQ(sim_.stats().fallback_actions, 2U);
  ASSERT_EQ(alt.size(), 4U);
  EXPECT_NE(std::get<Observation>(alt[3]).values, std::get<Observation>(out[3]).values);
}

TEST_P(FallbackTest, ARobotSilentForTheRobotTimeoutIsATimeoutNotAFallback) {
  Outbox out;
  for (int r = 0; r < 3; ++r) sim_.Handle(Act(0, r, 0.5F, 0.5F), &out);
  EXPECT_EQ(WakeAt(kT0 + 2s, &out), Due::kRobotTimeout);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(sim_.stats().fallback_actions, 0U);
  EXPECT_FALSE(sim_.has_action(3));
}

std::string FallbackName(const ::testing::TestParamInfo<bool>& param) {
  return param.param ? "Hold" : "Zero";
}
INSTANTIATE_TEST_SUITE_P(ZeroAndHold, FallbackTest, ::testing::Values(false, true), FallbackName);

}  // namespace
}  // namespace dcada::simserver
