// the five methods and the ablations end to end over the in-memory bus
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <map>
#include <set>
#include <vector>

#include "common/config/tables.h"
#include "common/runtime/in_process_run.h"
#include "common/runtime/run_experiment.h"
#include "tests/runtime/runtime_test_util.h"

namespace dcada::runtime {
namespace {

using protocol::Purpose;
using test::SmallExperiment;
using test::TestPolicy;

constexpr int kT = 100;  // horizon of these tests; Tc = 25 at the published fraction

RunResult RunMethod(const config::Experiment& e) { return RunInProcess(e, TestPolicy(e)); }

TEST(MethodsTest, NoMethodExceedsTheBudgetAndStepsByPurposeAddUp) {
  struct Case {
    const char* method;
    const char* ablation;
  };
  const std::vector<Case> cases = {{"dcada", "none"},        {"shared", "none"},
                                   {"obs_norm", "none"},     {"random_perturb", "none"},
                                   {"local_ft", "none"},     {"dcada", "no_crn"},
                                   {"dcada", "m1"},          {"dcada", "m4"},
                                   {"dcada", "always_best"}, {"dcada", "short_tc"},
                                   {"dcada", "long_tc"}};
  for (const Case& c : cases) {
    for (const char* env : {"mapping", "search_rescue"}) {
      const config::Experiment e = SmallExperiment(env, c.method, c.ablation, 3333, kT, 2);
      const RunResult r = RunMethod(e);
      const RunSummary& s = r.summary;
      const std::string what = std::string(env) + " " + c.method + " " + c.ablation;
      EXPECT_EQ(s.steps_used, 3333U) << what;
      EXPECT_EQ(s.steps_nominal + s.steps_evaluation + s.steps_gradient, s.steps_used) << what;
      std::uint64_t sum = 0;
      for (const auto& rec : r.log.rollouts) sum += static_cast<std::uint64_t>(rec.report.steps);
      EXPECT_EQ(sum, s.steps_used) << what;
      EXPECT_EQ(s.episodes + s.truncated_episodes, s.nominal_episodes) << what;
      EXPECT_EQ(s.scalar_feedback_bytes, 8 * r.log.returns_broadcast) << what;
      // the published convention: 8 bytes per rollout of every purpose, for every method
      EXPECT_EQ(s.rollouts, r.log.rollouts.size()) << what;
      EXPECT_EQ(s.published_feedback_bytes, 8 * s.rollouts) << what;
      EXPECT_GT(s.published_feedback_bytes, s.scalar_feedback_bytes) << what;
      EXPECT_EQ(s.task_metric_values.size(), s.episodes) << what;
      EXPECT_EQ(s.dropped_simulator + s.dropped_robots + s.dropped_coordinator, 0U) << what;
      const bool adapts = std::string(c.method) == "dcada";
      EXPECT_EQ(s.steps_evaluation > 0, adapts) << what;
      EXPECT_EQ(s.steps_gradient > 0, std::string(c.method) == "local_ft") << what;
    }
  }
}

TEST(MethodsTest, OneDcAdaRoundCostsExactlyNTimesMPlusOneTimesTc) {
  for (const char* ablation : {"none", "m1", "m4", "short_tc", "long_tc"}) {
    config::Experiment e = SmallExperiment("mapping", "dcada", "none", 1, kT);
    const config::MethodParams m = config::LoadMethod("dcada", ablation);
    e.method = m;
    const int tc = coord::ShortRolloutSteps(kT, m.short_rollout_fraction);
    const auto round = static_cast<std::uint64_t>(4 * (m.candidates + 1) * tc);
    e.budget = 3 * kT + round + kT / 2;  // three episodes, one round, half an episode
    const RunResult r = RunMethod(e);
    EXPECT_EQ(r.summary.steps_evaluation, round) << ablation;
    EXPECT_EQ(r.summary.decisions, 4U) << ablation;
    EXPECT_EQ(r.summary.scalar_feedback_bytes,
              8U * 4 * static_cast<std::uint64_t>(m.candidates + 1))
        << ablation;
    for (const auto& rec : r.log.rollouts) {
      if (rec.purpose == Purpose::kNominal) continue;
      EXPECT_EQ(rec.report.steps, tc) << ablation;
    }
    EXPECT_EQ(r.summary.truncated_episodes, 1U);
    EXPECT_EQ(r.summary.episodes, 3U);
  }
}

TEST(MethodsTest, CrnCandidatesShareTheSeedAndNoCrnOnesDoNot) {
  for (const char* ablation : {"none", "no_crn"}) {
    const RunResult r = RunMethod(SmallExperiment("mapping", "dcada", ablation, 8000, kT));
    std::map<std::int64_t, std::vector<std::uint64_t>> seeds;
    std::map<std::int64_t, std::vector<double>> returns;
    for (const auto& rec : r.log.rollouts) {
      if (rec.decision < 0) continue;
      seeds[rec.decision].push_back(rec.report.episode_seed);
      returns[rec.decision].push_back(rec.report.ret);
    }
    ASSERT_GE(seeds.size(), 8U);
    for (const auto& [d, s] : seeds) {
      if (s.size() != 9U) continue;  // a decision cut by the budget
      const std::set<std::uint64_t> distinct(s.begin(), s.end());
      EXPECT_EQ(distinct.size(), std::string(ablation) == "none" ? 1U : 9U) << ablation;
    }
  }
}

TEST(MethodsTest, UpdatesOnlyAboveTheMarginAndThenByExactlyAlphaSigmaEps) {
  for (const double tau : {0.0, 1e-3}) {
    config::Experiment e = SmallExperiment("warehouse", "dcada", "none", 15000, kT, 4);
    e.method.accept_margin = tau;
    const nn::Policy policy = TestPolicy(e);
    InProcessRun run(e, policy);
    InMemoryBus& bus = run.bus();
    const auto step = static_cast<float>(e.method.alpha * e.method.sigma);
    int accepted = 0, rejected = 0;
    // what each rollout was for (its announcement) and its return (the simulator's report), as
    // they pass on the bus: a decision may come before its rollouts are logged
    std::map<std::uint32_t, protocol::RolloutAnnounce> announced;
    std::map<std::uint32_t, double> returns;
    bus.Start();
    while (const protocol::Message* next = bus.Peek()) {
      if (const auto* a = std::get_if<protocol::RolloutAnnounce>(next))
        announced[a->rollout_id] = *a;
      if (const auto* r = std::get_if<protocol::RolloutReport>(next))
        returns[r->rollout_id] = r->ret;
      const auto* d = std::get_if<protocol::DecisionResult>(next);
      if (d == nullptr) {
        bus.DeliverOne();
        continue;
      }
      // recompute the decision from its rollouts' returns (S = 1: one baseline, M candidates)
      double r0 = 0.0;
      std::vector<double> rm(8, 0.0);
      int found = 0;
      for (const auto& [id, a] : announced) {
        if (a.round != d->round || a.robot != d->robot) continue;
        ASSERT_EQ(returns.count(id), 1U) << "decided before rollout " << id << " was reported";
        if (a.purpose == Purpose::kBaseline) r0 = returns[id];
        if (a.purpose == Purpose::kCandidate)
          rm.at(static_cast<std::size_t>(a.candidate)) = returns[id];
        ++found;
      }
      ASSERT_EQ(found, 9);
      const auto best = static_cast<int>(std::max_element(rm.begin(), rm.end()) - rm.begin());
      const bool should = rm[static_cast<std::size_t>(best)] - r0 > tau;
      EXPECT_EQ(d->accepted, should ? best : protocol::kNone);

      robot::RobotAgent& agent = run.robot(d->robot);
      const Eigen::VectorXf before = agent.phi();
      const Eigen::VectorXf eps = agent.candidate_noise(should ? best : 0);
      ASSERT_EQ(eps.size(), before.size());
      bus.DeliverOne();
      if (should) {
        ++accepted;
        for (Eigen::Index k = 0; k < before.size(); ++k) {
          volatile float delta = step * eps[k];
          ASSERT_EQ(agent.phi()[k], before[k] + delta);
        }
      } else {
        ++rejected;
        EXPECT_EQ(agent.phi(), before);
      }
    }
    run.CheckFinished();
    EXPECT_GT(accepted, 0) << tau;
    EXPECT_GT(rejected, 0) << tau;
    std::uint64_t total = 0;
    for (int i = 0; i < 4; ++i) {
      EXPECT_EQ(run.robot(i).stats().accepted_updates,
                run.coordinator().log().accepted_updates[static_cast<std::size_t>(i)]);
      total += run.robot(i).stats().accepted_updates;
    }
    EXPECT_EQ(total, static_cast<std::uint64_t>(accepted));
  }
}

TEST(MethodsTest, WithAnInfiniteMarginDcAdaPlaysTheSharedPolicyBitForBit) {
  for (const char* env : {"warehouse", "search_rescue", "mapping"}) {
    config::Experiment e = SmallExperiment(env, "dcada", "none", 6000, kT, 9);
    e.method.accept_margin = std::numeric_limits<double>::infinity();
    const RunResult dcada = RunMethod(e);
    const RunResult shared = RunMethod(SmallExperiment(env, "shared", "none", 6000, kT, 9));
    std::vector<const coord::RolloutRecord*> a, b;
    for (const auto& r : dcada.log.rollouts) {
      if (r.purpose == Purpose::kNominal && !r.truncated) a.push_back(&r);
    }
    for (const auto& r : shared.log.rollouts) {
      if (r.purpose == Purpose::kNominal) b.push_back(&r);
    }
    ASSERT_GE(a.size(), 3U) << env;
    ASSERT_GT(b.size(), a.size()) << env;  // under the same budget shared plays more episodes
    for (std::size_t k = 0; k < a.size(); ++k) {
      EXPECT_EQ(a[k]->seed, b[k]->seed);
      EXPECT_EQ(a[k]->report.ret, b[k]->report.ret) << env << " episode " << k;
      EXPECT_EQ(a[k]->report.steps, b[k]->report.steps);
      EXPECT_EQ(a[k]->report.progress, b[k]->report.progress);
      EXPECT_EQ(a[k]->report.collisions, b[k]->report.collisions);
    }
    EXPECT_EQ(dcada.summary.accepted_updates, (std::array<std::uint64_t, 4>{}));
    for (const auto& phi : dcada.final_phi) EXPECT_EQ(phi.norm(), 0.0F);
  }
}

TEST(MethodsTest, RandomPerturbationChangesParametersExactlyEveryKEpisodes) {
  const config::Experiment e = SmallExperiment("mapping", "random_perturb", "none", 1650, kT);
  const int k_interval = e.method.update_interval;
  const nn::Policy policy = TestPolicy(e);
  InProcessRun run(e, policy);
  std::vector<std::array<Eigen::VectorXf, 4>> at_episode;  // phi when each episode starts
  run.bus().set_observer([&](const protocol::Message& m) {
    const auto* a = std::get_if<protocol::RolloutAnnounce>(&m);
    if (a == nullptr || a->purpose != Purpose::kNominal) return;
    std::array<Eigen::VectorXf, 4> phis;
    for (int i = 0; i < 4; ++i) phis[static_cast<std::size_t>(i)] = run.robot(i).phi();
    at_episode.push_back(phis);
  });
  run.Run();
  ASSERT_EQ(at_episode.size(), 17U);
  for (std::size_t ep = 1; ep < at_episode.size(); ++ep) {
    const bool due = ep % static_cast<std::size_t>(k_interval) == 0;
    for (std::size_t i = 0; i < 4; ++i) {
      EXPECT_EQ(at_episode[ep][i] != at_episode[ep - 1][i], due) << "episode " << ep;
    }
  }
  EXPECT_EQ(run.coordinator().log().perturbations, 5U);
  EXPECT_EQ(run.robot(0).stats().perturbations, 5U);
  EXPECT_NE(run.robot(0).phi(), run.robot(1).phi());
}

TEST(MethodsTest, NormalisationStatisticsCoverExactlyTheRunsObservations) {
  const config::Experiment e = SmallExperiment("warehouse", "obs_norm", "none", 777, kT);
  const nn::Policy policy = TestPolicy(e);
  std::vector<double> first_rewards;
  for (int pass = 0; pass < 2; ++pass) {
    InProcessRun run(e, policy);
    run.Run();
    // every step each robot folds in exactly one observation of this run, nothing else
    for (int i = 0; i < 4; ++i) {
      EXPECT_EQ(run.robot(i).normalizer().count(), 777);
    }
    std::vector<double> rewards;
    for (const auto& r : run.coordinator().log().rollouts) rewards.push_back(r.report.ret);
    if (pass == 0) {
      first_rewards = rewards;
    } else {
      EXPECT_EQ(rewards, first_rewards);
    }
  }
  // and normalising changes what the frozen policy does
  const RunResult shared = RunMethod(SmallExperiment("warehouse", "shared", "none", 777, kT));
  EXPECT_NE(shared.log.rollouts[0].report.ret, first_rewards[0]);
}

TEST(MethodsTest, LocalFineTuningChangesPhiAndIsChargedAsGradientSteps) {
  for (const bool crn : {true, false}) {
    config::Experiment e = SmallExperiment("mapping", "local_ft", "none", 5 * (kT + 25), kT);
    e.method.crn = crn;
    const RunResult r = RunMethod(e);
    EXPECT_EQ(r.summary.steps_gradient, 5U * 25);
    EXPECT_EQ(r.summary.nominal_episodes, 5U);
    // four updates: the last gradient rollout ends the budget, its return is not needed
    for (std::size_t i = 0; i < 4; ++i) {
      EXPECT_GT(r.final_phi[i].norm(), 0.0F);
      EXPECT_EQ(r.summary.gradient_updates[i], 4U);
    }
    EXPECT_NE(r.final_phi[0], r.final_phi[1]);
    EXPECT_EQ(r.summary.scalar_feedback_bytes, 8U * (crn ? 9 : 4));
  }
}

TEST(MethodsTest, TwoEvaluationSeedsDoubleTheEvaluationCost) {
  config::Experiment e = SmallExperiment("mapping", "dcada", "none", 1, kT);
  e.method.eval_seeds = 2;
  e.budget = 3 * kT + 2 * 4 * 9 * 25 + kT;
  const RunResult r = RunMethod(e);
  EXPECT_EQ(r.summary.steps_evaluation, 2U * 4 * 9 * 25);
  EXPECT_EQ(r.summary.scalar_feedback_bytes, 8U * 2 * 4 * 9);
  EXPECT_EQ(r.summary.decisions, 4U);
  EXPECT_EQ(r.summary.episodes, 4U);
}

}  // namespace
}  // namespace dcada::runtime
