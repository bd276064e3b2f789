// batched rollouts give the sequential schedule's results: every method and ablation, several
// batch sizes, budgets that end inside a batch
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "common/runtime/in_process_run.h"
#include "common/runtime/run_experiment.h"
#include "tests/runtime/runtime_test_util.h"

namespace dcada::runtime {
namespace {

using test::SmallExperiment;
using test::TestPolicy;

void ExpectSameRun(const RunResult& a, const RunResult& b, const std::string& what) {
  const coord::RunLog& x = a.log;
  const coord::RunLog& y = b.log;
  ASSERT_EQ(x.rollouts.size(), y.rollouts.size()) << what;
  for (std::size_t i = 0; i < x.rollouts.size(); ++i) {
    const coord::RolloutRecord& p = x.rollouts[i];
    const coord::RolloutRecord& q = y.rollouts[i];
    SCOPED_TRACE(what + ", rollout " + std::to_string(i));
    EXPECT_EQ(p.rollout_id, q.rollout_id);
    EXPECT_EQ(p.purpose, q.purpose);
    EXPECT_EQ(p.episode, q.episode);
    EXPECT_EQ(p.decision, q.decision);
    EXPECT_EQ(p.round, q.round);
    EXPECT_EQ(p.robot, q.robot);
    EXPECT_EQ(p.candidate, q.candidate);
    EXPECT_EQ(p.repeat, q.repeat);
    EXPECT_EQ(p.seed, q.seed);
    EXPECT_EQ(p.max_steps, q.max_steps);
    EXPECT_EQ(p.truncated, q.truncated);
    EXPECT_EQ(p.return_broadcast, q.return_broadcast);
    EXPECT_EQ(p.report, q.report);  // returns bit for bit
  }
  ASSERT_EQ(x.decisions.size(), y.decisions.size()) << what;
  for (std::size_t i = 0; i < x.decisions.size(); ++i) {
    EXPECT_EQ(x.decisions[i].accepted, y.decisions[i].accepted) << what;
    EXPECT_EQ(x.decisions[i].baseline_return, y.decisions[i].baseline_return) << what;
    EXPECT_EQ(x.decisions[i].best_return, y.decisions[i].best_return) << what;
    EXPECT_EQ(x.decisions[i].complete, y.decisions[i].complete) << what;
  }
  EXPECT_EQ(x.steps_used, y.steps_used) << what;
  EXPECT_EQ(x.steps_nominal, y.steps_nominal) << what;
  EXPECT_EQ(x.steps_evaluation, y.steps_evaluation) << what;
  EXPECT_EQ(x.steps_gradient, y.steps_gradient) << what;
  EXPECT_EQ(x.rounds, y.rounds) << what;
  EXPECT_EQ(x.perturbations, y.perturbations) << what;
  EXPECT_EQ(x.returns_broadcast, y.returns_broadcast) << what;
  EXPECT_EQ(x.team_messages, y.team_messages) << what;
  EXPECT_EQ(x.accepted_updates, y.accepted_updates) << what;
  for (std::size_t r = 0; r < a.final_phi.size(); ++r) {
    EXPECT_TRUE(a.final_phi[r] == b.final_phi[r]) << what << ", robot " << r;
  }
}

TEST(BatchingTest, EveryBatchSizeGivesTheSequentialResults) {
  struct Case {
    const char* method;
    const char* ablation;
  };
  const std::vector<Case> cases = {
      {"dcada", "none"},    {"dcada", "no_crn"},        {"dcada", "m4"},     {"shared", "none"},
      {"obs_norm", "none"}, {"random_perturb", "none"}, {"local_ft", "none"}};
  // 4321 steps at T = 100: the budget runs out inside a decision and inside a batch
  for (const Case& c : cases) {
    config::Experiment e = SmallExperiment("mapping", c.method, c.ablation, 4321, 100, 5);
    const nn::Policy policy = TestPolicy(e);
    e.max_batch = 1;
    const RunResult sequential = RunInProcess(e, policy);
    for (const int b : {2, 5, 16}) {
      e.max_batch = b;
      ExpectSameRun(sequential, RunInProcess(e, policy),
                    std::string(c.method) + " " + c.ablation + " max_batch " + std::to_string(b));
    }
  }
}

TEST(BatchingTest, DcAdaBatchesAnIntervalWithTheFirstDecisionThenOneDecisionEach) {
  config::Experiment e = SmallExperiment("mapping", "dcada", "none", 100000, 100, 1);
  e.max_batch = 16;
  const nn::Policy policy = TestPolicy(e);
  InProcessRun run(e, policy);
  std::vector<int> sizes;  // batch_size of each batch's starts, once per batch
  run.bus().set_observer([&](const protocol::Message& m) {
    if (const auto* s = std::get_if<protocol::RolloutStart>(&m)) {
      if (sizes.size() <= s->batch_id) sizes.push_back(s->batch_size);
      EXPECT_EQ(sizes[s->batch_id], s->batch_size);
    }
  });
  run.Run();
  // K = 3 nominal episodes and robot 0's (M + 1) S = 9 evaluations, then robots 1..3's 9 each
  ASSERT_GE(sizes.size(), 8U);
  const std::vector<int> cycle = {12, 9, 9, 9};
  for (std::size_t i = 0; i < 8; ++i) EXPECT_EQ(sizes[i], cycle[i % 4]) << "batch " << i;
  EXPECT_EQ(run.sim().stats().batches, sizes.size());
  EXPECT_EQ(run.sim().stats().dropped(), 0U);
}

TEST(BatchingTest, ObsNormAndLocalFtRunOneRolloutAtATime) {
  for (const char* method : {"obs_norm", "local_ft"}) {
    config::Experiment e = SmallExperiment("mapping", method, "none", 2000, 100, 1);
    e.max_batch = 16;
    InProcessRun run(e, TestPolicy(e));
    run.Run();
    EXPECT_EQ(run.sim().stats().batches, run.coordinator().log().rollouts.size()) << method;
  }
}

}  // namespace
}  // namespace dcada::runtime
