// the coordinator against a scripted simulator: schedule, seeds, budget, accept/reject
#include "coordinator/coordinator.h"

#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <set>
#include <vector>

#include "common/config/tables.h"
#include "common/core/rng.h"

namespace dcada::coord {
namespace {

using protocol::Purpose;

constexpr int kHorizon = 100;

CoordinatorConfig Config(const std::string& method, std::uint64_t budget,
                         const std::string& ablation = "none") {
  CoordinatorConfig c;
  c.run_seed = 5;
  c.budget = budget;
  c.horizon = kHorizon;
  c.method = config::LoadMethod(method, ablation);
  return c;
}

// answers every RolloutStart with a report and records what the coordinator sent
struct FakeSim {
  std::function<double(const protocol::RolloutAnnounce&)> ret = [](const auto&) { return 1.0; };
  std::function<int(const protocol::RolloutStart&)> length = [](const auto&) { return kHorizon; };
  std::vector<protocol::RolloutAnnounce> announces;
  std::vector<protocol::RolloutStart> starts;
  std::vector<protocol::TeamEvent> events;
  std::vector<protocol::DecisionResult> decisions;
  std::vector<protocol::RolloutReturn> returns;
  std::vector<std::uint32_t> team_seqs;
  std::vector<std::string> trace;  // one letter per team message: A, R, D, E

  protocol::RolloutReport Report(const protocol::RolloutStart& s) const {
    protocol::RolloutReport r;
    r.rollout_id = s.rollout_id;
    r.episode_seed = s.episode_seed;
    r.steps = std::min(s.max_steps, length(s));
    r.max_steps = s.max_steps;
    r.done = r.steps < s.max_steps || r.steps >= kHorizon;
    r.ret = ret(announces.back());
    r.discounted_ret = 0.5 * r.ret;
    r.prefix_discounted_ret = 0.25 * r.ret;
    return r;
  }

  void Run(Coordinator& c) {
    protocol::Outbox queue;
    c.Start(&queue);
    while (!queue.empty()) {
      protocol::Outbox next;
      for (const auto& m : queue) {
        if (const auto* a = std::get_if<protocol::RolloutAnnounce>(&m)) {
          announces.push_back(*a);
          team_seqs.push_back(a->seq);
          trace.emplace_back("A");
        } else if (const auto* s = std::get_if<protocol::RolloutStart>(&m)) {
          starts.push_back(*s);
          c.Handle(Report(*s), &next);
        } else if (const auto* e = std::get_if<protocol::TeamEvent>(&m)) {
          events.push_back(*e);
          team_seqs.push_back(e->seq);
          trace.emplace_back("E");
        } else if (const auto* d = std::get_if<protocol::DecisionResult>(&m)) {
          decisions.push_back(*d);
          team_seqs.push_back(d->seq);
          trace.emplace_back("D");
        } else if (const auto* r = std::get_if<protocol::RolloutReturn>(&m)) {
          returns.push_back(*r);
          team_seqs.push_back(r->seq);
          trace.emplace_back("R");
        } else {
          ADD_FAILURE() << "the coordinator sent a message it must not send";
        }
      }
      queue = std::move(next);
    }
  }
};

TEST(CoordinatorTest, DcAdaFollowsAlgorithm1) {
  // three nominal episodes, then one round: for each robot a baseline and M candidates of Tc
  const int tc = 25, m = 8;
  Coordinator c(Config("dcada", 3 * kHorizon + 4 * (m + 1) * tc + kHorizon));
  FakeSim sim;
  sim.Run(c);
  ASSERT_TRUE(c.finished());
  EXPECT_EQ(c.short_rollout_steps(), tc);
  ASSERT_EQ(sim.announces.size(), 3U + 4U * (m + 1) + 1U);
  for (int k = 0; k < 3; ++k)
    EXPECT_EQ(sim.announces[static_cast<std::size_t>(k)].purpose, Purpose::kNominal);
  std::size_t k = 3;
  for (int robot = 0; robot < 4; ++robot) {
    EXPECT_EQ(sim.announces[k].purpose, Purpose::kBaseline);
    EXPECT_EQ(sim.announces[k].robot, robot);
    EXPECT_EQ(sim.starts[k].max_steps, tc);
    ++k;
    for (int cand = 0; cand < m; ++cand, ++k) {
      EXPECT_EQ(sim.announces[k].purpose, Purpose::kCandidate);
      EXPECT_EQ(sim.announces[k].robot, robot);
      EXPECT_EQ(sim.announces[k].candidate, cand);
      EXPECT_EQ(sim.starts[k].max_steps, tc);
    }
  }
  EXPECT_EQ(sim.announces[k].purpose, Purpose::kNominal);
  const RunLog& log = c.log();
  EXPECT_EQ(log.steps_evaluation, 4U * (m + 1) * tc);
  EXPECT_EQ(log.steps_nominal, 4U * kHorizon);
  EXPECT_EQ(log.returns_broadcast, 4U * (m + 1));
  ASSERT_EQ(log.decisions.size(), 4U);
  ASSERT_EQ(sim.decisions.size(), 4U);
  // each decision: DecisionStart, then (announce, return) x (M + 1), then the result
  const std::vector<std::string> head(sim.trace.begin(), sim.trace.begin() + 5);
  EXPECT_EQ(head, (std::vector<std::string>{"E", "A", "A", "A", "E"}));
  EXPECT_EQ(sim.events[1].kind, protocol::EventKind::kDecisionStart);
  EXPECT_EQ(sim.events[1].count, m);
}

TEST(CoordinatorTest, TeamMessagesAreNumberedFromRunStartToRunEnd) {
  Coordinator c(Config("dcada", 5000));
  FakeSim sim;
  sim.Run(c);
  for (std::size_t k = 0; k < sim.team_seqs.size(); ++k) ASSERT_EQ(sim.team_seqs[k], k);
  EXPECT_EQ(sim.events.front().kind, protocol::EventKind::kRunStart);
  EXPECT_EQ(sim.events.back().kind, protocol::EventKind::kRunEnd);
  EXPECT_EQ(c.log().team_messages, sim.team_seqs.size());
}

TEST(CoordinatorTest, CrnCandidatesShareTheDecisionSeedAndNoCrnOnesDoNot) {
  for (const char* ablation : {"none", "no_crn"}) {
    Coordinator c(Config("dcada", 12000, ablation));
    FakeSim sim;
    sim.Run(c);
    std::set<std::uint64_t> nominal_seeds, all_eval_seeds;
    std::int64_t decision = -2;
    std::set<std::uint64_t> seeds_of_decision;
    int decisions_checked = 0;
    const auto check = [&] {
      if (decision < 0) return;
      const bool crn = std::string(ablation) == "none";
      EXPECT_EQ(seeds_of_decision.size(), crn ? 1U : 9U) << ablation;
      ++decisions_checked;
    };
    for (const RolloutRecord& r : c.log().rollouts) {
      EXPECT_EQ(r.seed, r.report.episode_seed);
      if (r.purpose == Purpose::kNominal) {
        EXPECT_EQ(r.seed, core::EpisodeSeed(5, static_cast<std::uint64_t>(r.episode)));
        nominal_seeds.insert(r.seed);
        continue;
      }
      if (r.decision != decision) {
        check();
        decision = r.decision;
        seeds_of_decision.clear();
      }
      seeds_of_decision.insert(r.seed);
      all_eval_seeds.insert(r.seed);
    }
    ASSERT_GE(decisions_checked, 4) << ablation;
    // decisions differ from one another and from the nominal episodes
    for (std::uint64_t s : all_eval_seeds) EXPECT_EQ(nominal_seeds.count(s), 0U);
    EXPECT_GE(all_eval_seeds.size(), static_cast<std::size_t>(decisions_checked));
  }
}

TEST(CoordinatorTest, AcceptsTheBestCandidateOnlyAboveTheMargin) {
  struct Case {
    std::vector<double> deltas;  // R_m - R0 per candidate
    double tau;
    bool always;
    int expected;
  };
  const std::vector<Case> cases = {
      {{-1, 0.5, 2, 2, -3, 0, 0, 1}, 0.0, false, 2},     // argmax, ties to the lowest m
      {{-1, -0.5, -2, 0, 0, 0, 0, 0}, 0.0, false, -1},   // none beats the baseline strictly
      {{0.1, 0.4, 0.2, 0, 0, 0, 0, 0}, 0.5, false, -1},  // below the margin
      {{0.1, 0.6, 0.2, 0, 0, 0, 0, 0}, 0.5, false, 1},
      {{-1, -0.5, -2, -3, -3, -3, -3, -3}, 0.0, true, 1},  // always_best
      {{1, 1, 1, 1, 1, 1, 1, 1}, std::numeric_limits<double>::infinity(), false, -1},
  };
  for (const Case& cs : cases) {
    CoordinatorConfig cfg = Config("dcada", 3 * kHorizon + 4 * 9 * 25);
    cfg.method.accept_margin = cs.tau;
    cfg.method.always_accept = cs.always;
    Coordinator c(cfg);
    FakeSim sim;
    sim.ret = [&](const protocol::RolloutAnnounce& a) {
      if (a.purpose == Purpose::kBaseline) return 10.0;
      if (a.purpose == Purpose::kCandidate)
        return 10.0 + cs.deltas[static_cast<std::size_t>(a.candidate)];
      return 0.0;
    };
    sim.Run(c);
    // the last decision's rollouts used up the budget: only the first three are complete
    ASSERT_EQ(sim.decisions.size(), 3U);
    for (const auto& d : sim.decisions) EXPECT_EQ(d.accepted, cs.expected);
    const DecisionRecord& rec = c.log().decisions[0];
    EXPECT_TRUE(rec.complete);
    EXPECT_EQ(rec.baseline_return, 10.0);
    EXPECT_FALSE(c.log().decisions[3].complete);
    EXPECT_EQ(c.log().accepted_updates[0], cs.expected >= 0 ? 1U : 0U);
    EXPECT_EQ(c.log().accepted_updates[3], 0U);
  }
}

TEST(CoordinatorTest, NeverExceedsTheBudgetAndStepsByPurposeAddUp) {
  for (const char* method : {"dcada", "shared", "obs_norm", "random_perturb", "local_ft"}) {
    for (const std::uint64_t budget : {1ULL, 99ULL, 100ULL, 101ULL, 1299ULL, 5555ULL}) {
      Coordinator c(Config(method, budget));
      FakeSim sim;
      // some episodes end early (success)
      sim.length = [](const protocol::RolloutStart& s) {
        return s.episode_seed % 3 == 0 ? 37 : kHorizon;
      };
      sim.Run(c);
      const RunLog& log = c.log();
      ASSERT_TRUE(c.finished()) << method << " " << budget;
      EXPECT_EQ(log.steps_used, budget) << method << " " << budget;
      EXPECT_EQ(log.steps_nominal + log.steps_evaluation + log.steps_gradient, log.steps_used);
      std::uint64_t sum = 0;
      for (const auto& r : log.rollouts) {
        EXPECT_LE(r.report.steps, r.max_steps);
        sum += static_cast<std::uint64_t>(r.report.steps);
      }
      EXPECT_EQ(sum, budget);
      // a nominal episode cut by the budget is flagged
      const RolloutRecord& last = log.rollouts.back();
      if (last.purpose == Purpose::kNominal && last.max_steps < kHorizon && !last.report.done) {
        EXPECT_TRUE(last.truncated);
        EXPECT_EQ(log.truncated_episodes, 1U);
      }
      for (std::size_t k = 0; k + 1 < log.rollouts.size(); ++k) {
        EXPECT_FALSE(log.rollouts[k].truncated);
      }
    }
  }
}

TEST(CoordinatorTest, RandomPerturbationEveryKEpisodes) {
  Coordinator c(Config("random_perturb", 10 * kHorizon));
  FakeSim sim;
  sim.Run(c);
  std::vector<std::string> order;
  for (const auto& t : sim.trace) order.push_back(t);
  // E(start) A A A E(perturb) A A A E A A A E A E(end)
  const std::vector<std::string> expected = {"E", "A", "A", "A", "E", "A", "A", "A",
                                             "E", "A", "A", "A", "E", "A", "E"};
  EXPECT_EQ(order, expected);
  EXPECT_EQ(c.log().perturbations, 3U);
  EXPECT_EQ(c.log().returns_broadcast, 0U);
  EXPECT_EQ(c.log().steps_evaluation + c.log().steps_gradient, 0U);
}

TEST(CoordinatorTest, LocalFtReplaysTheNominalSeedForItsGradientRollout) {
  for (const bool crn : {true, false}) {
    CoordinatorConfig cfg = Config("local_ft", 3 * (kHorizon + 25));
    cfg.method.crn = crn;
    Coordinator c(cfg);
    FakeSim sim;
    sim.Run(c);
    const auto& rs = c.log().rollouts;
    ASSERT_EQ(rs.size(), 6U);
    for (std::size_t k = 0; k < rs.size(); k += 2) {
      EXPECT_EQ(rs[k].purpose, Purpose::kNominal);
      EXPECT_EQ(rs[k + 1].purpose, Purpose::kGradient);
      EXPECT_EQ(rs[k + 1].report.steps, 25);
      EXPECT_EQ(rs[k + 1].seed == rs[k].seed, crn);
      EXPECT_EQ(sim.starts[k].prefix_steps, crn ? 25 : 0);
      EXPECT_EQ(sim.starts[k].gamma, 0.99);
    }
    EXPECT_EQ(c.log().steps_gradient, 75U);
    // CRN: the prefix return and the gradient return; without: the gradient return only
    ASSERT_EQ(sim.returns.size(), crn ? 5U : 2U);  // the last gradient return is not needed
    if (crn) {
      EXPECT_EQ(sim.returns[0].kind, protocol::ReturnKind::kDiscountedPrefix);
      EXPECT_EQ(sim.returns[0].value, 0.25);
      EXPECT_EQ(sim.returns[1].kind, protocol::ReturnKind::kDiscounted);
      EXPECT_EQ(sim.returns[1].value, 0.5);
    }
  }
}

TEST(CoordinatorTest, EvaluationSeedsAverageSRollouts) {
  CoordinatorConfig cfg = Config("dcada", 3 * kHorizon + 2 * 4 * 9 * 25 + 1);
  cfg.method.eval_seeds = 2;
  Coordinator c(cfg);
  FakeSim sim;
  sim.ret = [](const protocol::RolloutAnnounce& a) {
    return a.candidate == 4 ? (a.repeat == 0 ? 3.0 : -1.0) : static_cast<double>(a.repeat);
  };
  sim.Run(c);
  EXPECT_EQ(c.log().steps_evaluation, 2U * 4 * 9 * 25);
  EXPECT_EQ(c.log().returns_broadcast, 2U * 4 * 9);
  const DecisionRecord& d = c.log().decisions[0];
  EXPECT_EQ(d.baseline_return, 0.5);
  EXPECT_EQ(d.best_candidate, 4);  // mean 1.0 beats 0.5
  EXPECT_EQ(d.best_return, 1.0);
  EXPECT_EQ(d.accepted, 4);
  // the two seeds of a decision differ; every candidate reuses them
  const auto& rs = c.log().rollouts;
  EXPECT_NE(rs[3].seed, rs[4].seed);
  EXPECT_EQ(rs[3].seed, rs[5].seed);
  EXPECT_EQ(rs[4].seed, rs[6].seed);
}

TEST(CoordinatorTest, AReportThatWasNotTheSimulatorsFailsTheRun) {
  {
    Coordinator c(Config("shared", 1000));
    protocol::Outbox out;
    EXPECT_THROW(c.Handle(protocol::RolloutReport{}, &out), std::runtime_error);  // before
  }
  const auto started = [](Coordinator* c, protocol::Outbox* out) {
    c->Start(out);
    const auto start = std::get<protocol::RolloutStart>((*out)[2]);
    out->clear();
    protocol::RolloutReport r;
    r.rollout_id = start.rollout_id;
    r.episode_seed = start.episode_seed;
    r.max_steps = start.max_steps;
    r.steps = 10;
    r.done = true;
    return r;
  };
  // each way a report can contradict what was started
  const std::vector<std::function<void(protocol::RolloutReport*)>> forgeries = {
      [](protocol::RolloutReport* r) { r->rollout_id += 1; },  // never started
      [](protocol::RolloutReport* r) { r->steps = r->max_steps + 1; },
      [](protocol::RolloutReport* r) { r->steps = 0; },
      [](protocol::RolloutReport* r) { r->done = false; },  // cut short without ending
      [](protocol::RolloutReport* r) { r->episode_seed += 1; },
      [](protocol::RolloutReport* r) { r->max_steps -= 1; },
  };
  for (std::size_t i = 0; i < forgeries.size(); ++i) {
    SCOPED_TRACE(i);
    Coordinator c(Config("shared", 1000));
    protocol::Outbox out;
    protocol::RolloutReport r = started(&c, &out);
    forgeries[i](&r);
    EXPECT_THROW(c.Handle(r, &out), std::runtime_error);
    EXPECT_TRUE(out.empty());
    EXPECT_EQ(c.log().steps_used, 0U);
  }
  // the genuine report is accepted; the same again is dropped, a different one fails the run
  Coordinator c(Config("shared", 1000));
  protocol::Outbox out;
  protocol::RolloutReport r = started(&c, &out);
  c.Handle(r, &out);
  EXPECT_EQ(c.log().steps_used, 10U);
  c.Handle(r, &out);
  EXPECT_EQ(c.stats().dropped_unexpected, 1U);
  EXPECT_EQ(c.log().steps_used, 10U);
  r.ret += 1.0;
  EXPECT_THROW(c.Handle(r, &out), std::runtime_error);
}

TEST(CoordinatorTest, ZeroBudgetEndsAtOnce) {
  Coordinator c(Config("dcada", 0));
  FakeSim sim;
  sim.Run(c);
  EXPECT_TRUE(c.finished());
  EXPECT_TRUE(sim.starts.empty());
  ASSERT_EQ(sim.events.size(), 2U);
  EXPECT_EQ(sim.events[1].kind, protocol::EventKind::kRunEnd);
}

// (an unknown method name cannot reach the coordinator: config parses it into config::Method)
TEST(CoordinatorTest, RejectsBadParameters) {
  CoordinatorConfig no_interval = Config("random_perturb", 10);
  no_interval.method.update_interval = 0;
  EXPECT_THROW(Coordinator{no_interval}, std::invalid_argument);
  CoordinatorConfig no_candidates = Config("dcada", 10);
  no_candidates.method.candidates = 0;
  EXPECT_THROW(Coordinator{no_candidates}, std::invalid_argument);
  CoordinatorConfig no_horizon = Config("dcada", 10);
  no_horizon.horizon = 0;
  EXPECT_THROW(Coordinator{no_horizon}, std::invalid_argument);
  EXPECT_EQ(ShortRolloutSteps(500, 0.25), 125);
  EXPECT_EQ(ShortRolloutSteps(500, 0.1), 50);    // the short_tc ablation
  EXPECT_EQ(ShortRolloutSteps(500, 0.125), 63);  // 62.5 rounds away from zero
  EXPECT_EQ(ShortRolloutSteps(3, 0.01), 1);
}

}  // namespace
}  // namespace dcada::coord
