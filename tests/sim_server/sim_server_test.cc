// the simulator server: own observations per robot, stepping, reports, dropped messages
#include "sim_server/sim_server.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "common/config/experiment.h"
#include "common/eval/controller.h"
#include "common/eval/episode.h"
#include "common/results/results.h"

namespace dcada::simserver {
namespace {

using protocol::Action;
using protocol::Observation;
using protocol::Outbox;
using protocol::RolloutReport;
using protocol::RolloutStart;

config::Experiment Exp(const char* env, int horizon = 60) {
  config::Overrides o;
  o.env = env;
  o.level = "H3";
  config::Experiment e = config::LoadExperiment(std::nullopt, o);
  e.env.common.horizon = horizon;
  return e;
}

SimServer MakeServer(const config::Experiment& e) { return SimServer(e.env, e.sensors, e.stress); }

RolloutStart Start(std::uint32_t id, std::uint64_t seed, int max_steps, int prefix = 0,
                   double gamma = 1.0) {
  RolloutStart s;
  s.rollout_id = id;
  s.batch_id = id;  // a batch of one
  s.episode_seed = seed;
  s.max_steps = max_steps;
  s.prefix_steps = prefix;
  s.gamma = gamma;
  return s;
}

Action Act(std::uint32_t id, int step, int robot, float ax = 0.0F, float ay = 0.0F) {
  Action a;
  a.batch_id = id;
  a.rows = 1;
  a.rollout_id[0] = id;
  a.step = step;
  a.robot = robot;
  a.a[0] = ax;
  a.a[1] = ay;
  return a;
}

// a deterministic action per (step, robot) that moves the robots
Action Scripted(std::uint32_t id, int step, int robot) {
  const float ax = std::sin(0.1F * static_cast<float>(step + 3 * robot));
  const float ay = std::cos(0.07F * static_cast<float>(2 * step - robot));
  return Act(id, step, robot, ax, ay);
}

// answers every observation with the scripted action until the report; returns it
RolloutReport Drive(SimServer& sim, std::uint32_t id, Outbox out) {
  while (true) {
    Outbox next;
    for (const auto& m : out) {
      if (const auto* r = std::get_if<RolloutReport>(&m)) return *r;
      const auto& o = std::get<Observation>(m);
      sim.Handle(Scripted(id, o.step, o.robot), &next);
    }
    out = std::move(next);
    if (out.empty()) ADD_FAILURE() << "the simulator stopped sending";
    if (out.empty()) return {};
  }
}

TEST(SimServerTest, SendsEachRobotOnlyItsOwnObservation) {
  const auto e = Exp("warehouse");
  SimServer sim = MakeServer(e);
  Outbox out;
  sim.Handle(Start(0, 1234, 50), &out);
  ASSERT_EQ(out.size(), 4U);
  const sim::World world(e.env, e.sensors, e.stress);
  sim::WorldState state;
  world.Reset(1234, &state);
  for (int i = 0; i < 4; ++i) {
    const auto& o = std::get<Observation>(out[static_cast<std::size_t>(i)]);
    EXPECT_EQ(o.robot, i);
    EXPECT_EQ(o.step, 0);
    EXPECT_EQ(o.rows, 1);
    EXPECT_EQ(o.rollout_id[0], 0U);
    ASSERT_EQ(o.dim, 73);
    const float* expected = world.Observation(state, i);
    for (int k = 0; k < o.dim; ++k) EXPECT_EQ(o.values[static_cast<std::size_t>(k)], expected[k]);
    for (int k = o.dim; k < protocol::kMaxObsDim; ++k) {
      EXPECT_EQ(o.values[static_cast<std::size_t>(k)], 0.0F);
    }
  }
}

TEST(SimServerTest, StepsOnlyWhenAllFourActionsArrived) {
  SimServer sim = MakeServer(Exp("mapping"));
  Outbox out;
  sim.Handle(Start(0, 5, 50), &out);
  out.clear();
  for (int i = 0; i < 3; ++i) sim.Handle(Act(0, 0, i), &out);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(sim.state().t, 0);
  sim.Handle(Act(0, 0, 3), &out);
  EXPECT_EQ(sim.state().t, 1);
  ASSERT_EQ(out.size(), 4U);
  EXPECT_EQ(std::get<Observation>(out[0]).step, 1);
}

TEST(SimServerTest, ResendsTheStepToLateRobotsAndTakesRepeatedAnswersAsHarmless) {
  SimServer sim = MakeServer(Exp("mapping"));
  Outbox out;
  sim.Handle(Start(0, 5, 50), &out);
  const Observation first = std::get<Observation>(out[2]);
  out.clear();
  sim.Handle(Act(0, 0, 0), &out);
  sim.Handle(Act(0, 0, 1), &out);
  // robots 2 and 3 are late: their observations go again, the same ones
  sim.ResendObservations(&out);
  ASSERT_EQ(out.size(), 2U);
  const Observation again = std::get<Observation>(out[0]);
  EXPECT_EQ(again.robot, 2);
  EXPECT_EQ(again.step, first.step);
  EXPECT_TRUE(std::equal(again.row(0), again.row(0) + again.dim, first.row(0)));
  EXPECT_EQ(std::get<Observation>(out[1]).robot, 3);
  EXPECT_EQ(sim.stats().observations_resent, 2U);
  out.clear();
  // robot 1 answers its (original) observation twice: harmless, not dropped
  sim.Handle(Act(0, 0, 1), &out);
  sim.Handle(Act(0, 0, 2), &out);
  sim.Handle(Act(0, 0, 3), &out);
  EXPECT_EQ(sim.state().t, 1);
  ASSERT_EQ(out.size(), 4U);
  sim.Handle(Act(0, 0, 2), &out);  // the answer to the resend comes after the step
  EXPECT_EQ(sim.stats().repeated_actions, 2U);
  EXPECT_EQ(sim.stats().dropped(), 0U);
  // a step that is far off is still dropped
  sim.Handle(Act(0, 7, 2), &out);
  EXPECT_EQ(sim.stats().dropped_step_mismatch, 1U);
}

TEST(SimServerTest, ReportEqualsRunEpisodeWithTheSameActions) {
  for (const char* env : {"warehouse", "search_rescue", "mapping"}) {
    const auto e = Exp(env, 80);
    SimServer sim = MakeServer(e);
    Outbox out;
    sim.Handle(Start(3, 99, 1000), &out);
    const RolloutReport rep = Drive(sim, 3, out);

    // the same episode through eval::RunEpisode with a controller giving the same actions
    struct ScriptController : eval::Controller {
      int step = 0;
      void Act(int robot, const float*, float* a) override {
        const Action s = Scripted(0, step, robot);
        a[0] = s.a[0];
        a[1] = s.a[1];
        if (robot == 3) ++step;
      }
    } controller;
    const sim::World world(e.env, e.sensors, e.stress);
    sim::WorldState state;
    const eval::EpisodeRecord ref = eval::RunEpisode(world, 99, controller, &state);
    EXPECT_EQ(rep.rollout_id, 3U);
    EXPECT_EQ(rep.episode_seed, 99U);
    EXPECT_EQ(rep.ret, ref.reward) << env;
    EXPECT_EQ(rep.steps, ref.steps) << env;
    EXPECT_EQ(rep.success, ref.success) << env;
    EXPECT_EQ(rep.progress, ref.progress) << env;
    EXPECT_TRUE(rep.done);
    const auto named = results::NamedCounters(e.env.kind, rep);
    ASSERT_EQ(named.size(), ref.counters.size()) << env;
    for (std::size_t k = 0; k < named.size(); ++k) {
      EXPECT_EQ(named[k].first, ref.counters[k].first) << env;
      EXPECT_EQ(named[k].second, ref.counters[k].second) << env << " " << named[k].first;
    }
  }
}

TEST(SimServerTest, StopsAtMaxStepsAndComputesDiscountedReturns) {
  const auto e = Exp("mapping", 100);
  SimServer sim = MakeServer(e);
  Outbox out;
  sim.Handle(Start(0, 7, 20, /*prefix=*/5, /*gamma=*/0.9), &out);
  const RolloutReport rep = Drive(sim, 0, out);
  EXPECT_EQ(rep.steps, 20);
  EXPECT_EQ(rep.max_steps, 20);
  EXPECT_FALSE(rep.done);

  // the same 20 steps by hand
  const sim::World world(e.env, e.sensors, e.stress);
  sim::WorldState state;
  world.Reset(7, &state);
  double total = 0.0, discounted = 0.0, prefix = 0.0, g = 1.0;
  for (int t = 0; t < 20; ++t) {
    sim::JointAction a{};
    for (int i = 0; i < 4; ++i) {
      const Action s = Scripted(0, t, i);
      a[static_cast<std::size_t>(i)] = {s.a[0], s.a[1]};
    }
    const double r = world.Step(a, &state).reward;
    total += r;
    discounted += g * r;
    g *= 0.9;
    if (t + 1 == 5) prefix = discounted;
  }
  EXPECT_EQ(rep.ret, total);
  EXPECT_EQ(rep.discounted_ret, discounted);
  EXPECT_EQ(rep.prefix_discounted_ret, prefix);
  EXPECT_NE(rep.discounted_ret, rep.ret);
}

TEST(SimServerTest, CountsAndDropsUnexpectedMessages) {
  const auto e = Exp("search_rescue");
  SimServer reference = MakeServer(e);
  Outbox ref_out;
  reference.Handle(Start(1, 42, 30), &ref_out);
  const RolloutReport expected = Drive(reference, 1, ref_out);

  SimServer sim = MakeServer(e);
  Outbox out;
  sim.Handle(Start(1, 42, 30), &out);
  Outbox junk;
  sim.Handle(Act(1, 0, 4), &junk);                                           // unknown robot
  sim.Handle(Act(1, 0, -1), &junk);                                          // unknown robot
  sim.Handle(Act(2, 0, 0), &junk);                                           // another rollout
  sim.Handle(Act(1, 3, 0), &junk);                                           // another step
  sim.Handle(Act(1, 0, 0, std::numeric_limits<float>::quiet_NaN()), &junk);  // malformed
  sim.Handle(Start(1, 42, 30), &junk);                                       // repeated start
  sim.Handle(Start(5, 42, 0), &junk);                                        // max_steps 0
  sim.Handle(Scripted(1, 0, 2), &junk);
  sim.Handle(Scripted(1, 0, 2), &junk);  // duplicate
  EXPECT_TRUE(junk.empty());
  EXPECT_EQ(sim.stats().dropped_unknown_robot, 2U);
  EXPECT_EQ(sim.stats().dropped_wrong_rollout, 2U);
  EXPECT_EQ(sim.stats().dropped_step_mismatch, 1U);
  EXPECT_EQ(sim.stats().dropped_malformed, 2U);
  EXPECT_EQ(sim.stats().dropped_duplicate, 1U);
  EXPECT_EQ(sim.stats().dropped(), 8U);
  EXPECT_EQ(sim.state().t, 0);

  // the rollout is unharmed: the remaining actions give the undisturbed report
  for (int i : {0, 1, 3}) sim.Handle(Scripted(1, 0, i), &junk);
  const RolloutReport rep = Drive(sim, 1, junk);
  EXPECT_EQ(rep.ret, expected.ret);
  EXPECT_EQ(rep.steps, expected.steps);
  EXPECT_EQ(rep.dropped_messages, 8U);

  // after the report nothing is running: actions are stale
  Outbox after;
  sim.Handle(Act(1, rep.steps, 0), &after);
  EXPECT_TRUE(after.empty());
  EXPECT_EQ(sim.stats().dropped_wrong_rollout, 3U);
}

TEST(SimServerTest, RecordsTheFirstNonFiniteActionWithRobotStepAndRollout) {
  const auto e = Exp("mapping");
  SimServer sim = MakeServer(e);
  Outbox out;
  sim.Handle(Start(7, 42, 30), &out);
  for (int step = 0; step < 3; ++step) {
    Outbox next;
    for (int r = 0; r < 4; ++r) sim.Handle(Scripted(7, step, r), &next);
  }
  EXPECT_FALSE(sim.first_non_finite().has_value());
  Outbox junk;
  sim.Handle(Act(7, 3, 2, 0.5F, std::numeric_limits<float>::infinity()), &junk);
  sim.Handle(Act(7, 3, 1, std::numeric_limits<float>::quiet_NaN()), &junk);  // not the first
  EXPECT_TRUE(junk.empty());
  EXPECT_EQ(sim.stats().dropped_malformed, 2U);
  ASSERT_TRUE(sim.first_non_finite().has_value());
  const NonFiniteAction& f = *sim.first_non_finite();
  EXPECT_EQ(f, (NonFiniteAction{2, 3, 7, std::numeric_limits<float>::infinity()}));
  EXPECT_EQ(f.Describe(), "robot 2 sent a non-finite action (inf) at step 3 of rollout 7");
  NonFiniteAction nan = f;
  nan.value = -std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(nan.Describe(), "robot 2 sent a non-finite action (nan) at step 3 of rollout 7");
  nan.value = -std::numeric_limits<float>::infinity();
  EXPECT_EQ(nan.Describe(), "robot 2 sent a non-finite action (-inf) at step 3 of rollout 7");
}

TEST(SimServerTest, ANewGroupJoinsTheLiveWorldsAtTheNextStep) {
  SimServer sim = MakeServer(Exp("mapping"));
  Outbox out;
  sim.Handle(Start(0, 1, 50), &out);
  for (int i = 0; i < 3; ++i) sim.Handle(Act(0, 0, i), &out);
  out.clear();
  sim.Handle(Start(1, 2, 50), &out);  // during step 0: waits for the step's end
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(sim.live(), 1);
  sim.Handle(Act(0, 0, 3), &out);
  ASSERT_EQ(out.size(), 4U);
  const auto& o = std::get<Observation>(out[0]);
  EXPECT_EQ(o.step, 1);
  ASSERT_EQ(o.rows, 2);
  EXPECT_EQ(o.rollout_id[0], 0U);
  EXPECT_EQ(o.rollout_id[1], 1U);
  EXPECT_EQ(sim.state(0).t, 1);
  EXPECT_EQ(sim.state(1).t, 0);  // its own episode starts at its own step 0
  EXPECT_EQ(sim.state(1).seed, 2U);
  // actions now answer both rows
  Action two = Act(0, 1, 0);
  sim.Handle(two, &out);
  EXPECT_EQ(sim.stats().dropped_wrong_rollout, 1U);
}

// answers every batched observation with each row's scripted action (keyed by its rollout)
// until no world is left; returns the reports in the order they came
std::vector<RolloutReport> DriveBatch(SimServer& sim, Outbox out) {
  std::vector<RolloutReport> reports;
  while (!out.empty()) {
    Outbox next;
    for (const auto& m : out) {
      if (const auto* r = std::get_if<RolloutReport>(&m)) {
        reports.push_back(*r);
        continue;
      }
      const auto& o = std::get<Observation>(m);
      Action a;
      a.batch_id = o.batch_id;
      a.step = o.step;
      a.robot = o.robot;
      a.rows = o.rows;
      for (int k = 0; k < o.rows; ++k) {
        const auto uk = static_cast<std::size_t>(k);
        a.rollout_id[uk] = o.rollout_id[uk];
        const Action s = Scripted(o.rollout_id[uk], o.step, o.robot);
        a.a[2 * uk] = s.a[0];
        a.a[2 * uk + 1] = s.a[1];
      }
      sim.Handle(a, &next);
    }
    out = std::move(next);
  }
  return reports;
}

TEST(SimServerTest, ABatchStepsItsWorldsSideBySideAsIfEachRanAlone) {
  const auto e = Exp("search_rescue", 40);
  // three rollouts of batch 5: different seeds and lengths, one with a discounted prefix
  std::vector<RolloutStart> starts = {Start(10, 1, 20), Start(11, 2, 7, 3, 0.9),
                                      Start(12, 3, 1000)};
  SimServer sim = MakeServer(e);
  Outbox out;
  for (RolloutStart& s : starts) {
    s.batch_id = 5;
    s.batch_size = 3;
    out.clear();
    sim.Handle(s, &out);
    // nothing runs before the batch is complete
    if (s.rollout_id != 12) {
      EXPECT_TRUE(out.empty());
    }
  }
  ASSERT_EQ(out.size(), 4U);
  const auto& first = std::get<Observation>(out[2]);
  EXPECT_EQ(first.robot, 2);
  EXPECT_EQ(first.rows, 3);
  EXPECT_EQ(first.rollout_id[1], 11U);
  const std::vector<RolloutReport> reports = DriveBatch(sim, out);
  ASSERT_EQ(reports.size(), 3U);
  // the shortest ends first; the simulator stepped each world once per step it ran
  EXPECT_EQ(reports[0].rollout_id, 11U);
  EXPECT_EQ(reports[0].steps, 7);
  std::uint64_t steps = 0;
  for (const RolloutReport& r : reports) steps += static_cast<std::uint64_t>(r.steps);
  EXPECT_EQ(sim.stats().steps, steps);
  EXPECT_EQ(sim.stats().batches, 1U);
  EXPECT_EQ(
      sim.stats().lock_steps,
      static_cast<std::uint64_t>(std::max({reports[0].steps, reports[1].steps, reports[2].steps})));
  // each report equals that rollout's alone (a batch of one), bit for bit
  for (const RolloutReport& r : reports) {
    SimServer alone = MakeServer(e);
    Outbox o;
    const RolloutStart& s = starts[r.rollout_id - 10];
    alone.Handle(Start(s.rollout_id, s.episode_seed, s.max_steps, s.prefix_steps, s.gamma), &o);
    EXPECT_EQ(DriveBatch(alone, o).at(0), r) << r.rollout_id;
  }
}

TEST(SimServerTest, BatchActionsMustAnswerTheLiveRowsInOrder) {
  SimServer sim = MakeServer(Exp("mapping"));
  Outbox out;
  for (std::uint32_t id : {0U, 1U}) {
    RolloutStart s = Start(id, id + 1, 50);
    s.batch_id = 0;
    s.batch_size = 2;
    sim.Handle(s, &out);
  }
  ASSERT_EQ(sim.live(), 2);
  Action a = Act(0, 0, 0);
  a.batch_id = 0;
  sim.Handle(a, &out);  // one row for two worlds
  a.rows = 2;
  a.rollout_id = {1, 0};  // the rows swapped
  sim.Handle(a, &out);
  EXPECT_EQ(sim.stats().dropped_wrong_rollout, 2U);
  a.rollout_id = {0, 1};
  a.a[3] = std::numeric_limits<float>::quiet_NaN();
  sim.Handle(a, &out);
  EXPECT_EQ(sim.stats().dropped_malformed, 1U);
  EXPECT_EQ(sim.actions_received(), 0);
  // a start of another size for the same batch, a repeated id: dropped
  RolloutStart again = Start(2, 9, 50);
  again.batch_id = 0;
  again.batch_size = 3;
  sim.Handle(again, &out);
  RolloutStart old = Start(1, 9, 50);
  old.batch_id = 1;
  sim.Handle(old, &out);
  EXPECT_EQ(sim.stats().dropped_wrong_rollout, 4U);
  // a start of batch size 0 or beyond the capacity is malformed
  RolloutStart big = Start(5, 9, 50);
  big.batch_id = 3;
  big.batch_size = protocol::kMaxBatch + 1;
  sim.Handle(big, &out);
  big.batch_size = 0;
  sim.Handle(big, &out);
  EXPECT_EQ(sim.stats().dropped_malformed, 3U);
  // a newer group joins the two running worlds at the next step; nothing is abandoned
  RolloutStart next = Start(7, 9, 50);
  next.batch_id = 4;
  sim.Handle(next, &out);
  EXPECT_EQ(sim.live(), 2);
  for (int r = 0; r < 4; ++r) {
    Action both = Act(0, 0, r);
    both.rows = 2;
    both.rollout_id = {0, 1};
    sim.Handle(both, &out);
  }
  EXPECT_EQ(sim.live(), 3);
  EXPECT_EQ(sim.stats().dropped(), 7U);
}

}  // namespace
}  // namespace dcada::simserver
