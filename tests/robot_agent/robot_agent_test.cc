// the robot agent: own observation -> own action, and its reactions to team messages
#include "robot_agent/robot_agent.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>
#include <variant>
#include <vector>

#include "common/config/tables.h"
#include "common/core/rng.h"

namespace dcada::robot {
namespace {

using protocol::EventKind;
using protocol::Outbox;
using protocol::Purpose;

constexpr int kObs = 70;
constexpr std::uint64_t kSeed = 17;

nn::Policy MakePolicy() {
  nn::PolicyArch arch;
  arch.obs_dim = kObs;
  arch.hidden = 32;
  return nn::Policy::Random(arch, 3);
}

RobotAgent MakeAgent(const std::string& method, int robot = 0) {
  RobotConfig c;
  c.robot = robot;
  c.run_seed = kSeed;
  c.method = config::LoadMethod(method);
  return RobotAgent(c, MakePolicy());
}

protocol::Observation Obs(std::uint32_t rollout, int step, int robot, std::uint64_t seed = 1) {
  protocol::Observation o;
  o.batch_id = rollout;  // a batch of one
  o.rows = 1;
  o.rollout_id[0] = rollout;
  o.step = step;
  o.robot = robot;
  o.dim = kObs;
  core::Rng rng(seed * 1000 + static_cast<std::uint64_t>(step));
  for (int k = 0; k < kObs; ++k)
    o.values[static_cast<std::size_t>(k)] = static_cast<float>(rng.Uniform());
  return o;
}

// the same observation at another simulator step (steps are numbered over the run)
protocol::Observation At(protocol::Observation o, int step) {
  o.step = step;
  return o;
}

// builds team messages with consecutive sequence numbers
struct Team {
  std::uint32_t seq = 0;
  protocol::TeamEvent Event(EventKind kind, int robot = protocol::kNone, int count = 0) {
    protocol::TeamEvent e;
    e.seq = seq++;
    e.kind = kind;
    e.robot = robot;
    e.count = count;
    return e;
  }
  protocol::RolloutAnnounce Announce(std::uint32_t id, Purpose p, int robot = protocol::kNone,
                                     int candidate = protocol::kNone) {
    protocol::RolloutAnnounce a;
    a.seq = seq++;
    a.rollout_id = id;
    a.purpose = p;
    a.robot = robot;
    a.candidate = candidate;
    return a;
  }
  protocol::DecisionResult Decision(int robot, int accepted) {
    protocol::DecisionResult d;
    d.seq = seq++;
    d.robot = robot;
    d.accepted = accepted;
    return d;
  }
  protocol::RolloutReturn Return(std::uint32_t id, Purpose p, protocol::ReturnKind kind,
                                 double value) {
    protocol::RolloutReturn r;
    r.seq = seq++;
    r.rollout_id = id;
    r.purpose = p;
    r.kind = kind;
    r.value = value;
    return r;
  }
};

using AnyTeam = std::variant<protocol::RolloutAnnounce, protocol::RolloutReturn,
                             protocol::DecisionResult, protocol::TeamEvent>;

// a DC-Ada decision of `robot` as the coordinator sends it (S = 1): the baseline's and each
// candidate's announcement (rollout ids from *id on; the baseline's only if `baseline`), their
// returns, chosen so that the decision rule gives `accepted` (tau = 0), then the DecisionResult
std::vector<AnyTeam> DecisionWithReturns(Team& team, int robot, int accepted, std::uint32_t* id,
                                         int candidates, bool baseline = true) {
  std::vector<AnyTeam> msgs;
  std::vector<std::pair<std::uint32_t, Purpose>> ids;
  if (baseline) {
    msgs.emplace_back(team.Announce(*id, Purpose::kBaseline, robot));
    ids.emplace_back((*id)++, Purpose::kBaseline);
  } else {
    ids.emplace_back(*id - 1, Purpose::kBaseline);  // announced already, as the latest
  }
  for (int m = 0; m < candidates; ++m) {
    msgs.emplace_back(team.Announce(*id, Purpose::kCandidate, robot, m));
    ids.emplace_back((*id)++, Purpose::kCandidate);
  }
  for (std::size_t k = 0; k < ids.size(); ++k) {
    const bool best = static_cast<int>(k) - 1 == accepted;
    msgs.emplace_back(
        team.Return(ids[k].first, ids[k].second, protocol::ReturnKind::kTotal, best ? 2.0 : 0.0));
  }
  msgs.emplace_back(team.Decision(robot, accepted));
  return msgs;
}

void Deliver(RobotAgent& agent, const std::vector<AnyTeam>& msgs, Outbox* out) {
  for (const AnyTeam& m : msgs) std::visit([&](const auto& x) { agent.Handle(x, out); }, m);
}

// row 0's action of an action message
std::array<float, 2> Row0(const protocol::Message& m) {
  const auto& a = std::get<protocol::Action>(m);
  EXPECT_GE(a.rows, 1);
  return {a.a[0], a.a[1]};
}

// the action the agent sends for a one-row observation
struct Acted {
  std::array<float, 2> a{};
  int step = 0;
  int robot = 0;
};
Acted ActOn(RobotAgent& agent, const protocol::Observation& o) {
  Outbox out;
  agent.Handle(o, &out);
  EXPECT_EQ(out.size(), 1U);
  if (out.size() != 1U) return {};
  EXPECT_EQ(std::get<protocol::Action>(out[0]).rows, 1);
  const auto& m = std::get<protocol::Action>(out[0]);
  return {Row0(out[0]), m.step, m.robot};
}

// pi(g_phi(o)) computed outside the agent
std::array<float, 2> Expected(const Eigen::VectorXf* phi, const protocol::Observation& o) {
  const nn::Policy policy = MakePolicy();
  std::vector<float> x(o.values.begin(), o.values.begin() + kObs);
  if (phi != nullptr) {
    nn::Transform t(kObs);
    t.set_params(*phi);
    t.Apply(x.data(), x.data());
  }
  std::array<float, 2> a{};
  policy.Act(x.data(), a.data());
  return a;
}

TEST(RobotAgentTest, AResentObservationOfTheLastStepGetsTheSameActionAgain) {
  RobotAgent agent = MakeAgent("obs_norm", 1);
  Team team;
  Outbox out;
  agent.Handle(team.Event(EventKind::kRunStart), &out);
  agent.Handle(team.Announce(0, Purpose::kNominal), &out);
  agent.Handle(Obs(0, 0, 1), &out);
  ASSERT_EQ(out.size(), 1U);
  const protocol::Action first = std::get<protocol::Action>(out[0]);
  const std::int64_t seen = agent.normalizer().count();
  out.clear();
  agent.Handle(Obs(0, 0, 1), &out);  // resent by the simulator: the action was lost
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(std::get<protocol::Action>(out[0]), first);
  EXPECT_EQ(agent.stats().actions_resent, 1U);
  EXPECT_EQ(agent.normalizer().count(), seen);  // learnt from once
  EXPECT_EQ(agent.stats().dropped(), 0U);
  out.clear();
  agent.Handle(Obs(0, 1, 1), &out);
  EXPECT_EQ(out.size(), 1U);
  out.clear();
  agent.Handle(Obs(0, 0, 1), &out);  // older than the last step: stale
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(agent.stats().dropped_stale, 1U);
}

TEST(RobotAgentTest, ActsOnlyOnItsOwnObservation) {
  RobotAgent agent = MakeAgent("shared", 2);
  Team team;
  Outbox out;
  agent.Handle(team.Event(EventKind::kRunStart), &out);
  agent.Handle(team.Announce(0, Purpose::kNominal), &out);
  agent.Handle(Obs(0, 0, 1), &out);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(agent.stats().dropped_wrong_robot, 1U);
  const Acted a = ActOn(agent, Obs(0, 0, 2));
  EXPECT_EQ(a.robot, 2);
  EXPECT_EQ(a.step, 0);
  EXPECT_EQ(a.a, Expected(nullptr, Obs(0, 0, 2)));
}

TEST(RobotAgentTest, ANonFiniteActionFailsNamingTheRobot) {
  // a policy whose action heads' biases are NaN (a broken checkpoint would be refused at load;
  // this is the last line of defence)
  const nn::Policy good = MakePolicy();
  std::vector<nn::NamedTensor> tensors = good.Tensors();
  for (nn::NamedTensor& t : tensors) {
    if (t.shape == std::vector<int>{2}) t.data[1] = std::numeric_limits<float>::quiet_NaN();
  }
  RobotConfig c;
  c.robot = 3;
  c.run_seed = kSeed;
  c.method = config::LoadMethod("shared");
  RobotAgent agent(c, nn::Policy::FromTensors(good.arch(), tensors));
  Team team;
  Outbox out;
  agent.Handle(team.Event(EventKind::kRunStart), &out);
  agent.Handle(team.Announce(4, Purpose::kNominal), &out);
  out.clear();
  try {
    agent.Handle(Obs(4, 6, 3), &out);
    ADD_FAILURE() << "a NaN action was sent";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()),
              "robot 3: the policy gave a non-finite action (nan) for rollout 4 at simulator "
              "step 6");
  }
  EXPECT_EQ(agent.stats().actions_sent, 0U);
}

TEST(RobotAgentTest, DcAdaAtZeroPhiActsExactlyAsTheSharedPolicy) {
  RobotAgent shared = MakeAgent("shared");
  RobotAgent dcada = MakeAgent("dcada");
  Team t1, t2;
  Outbox out;
  shared.Handle(t1.Event(EventKind::kRunStart), &out);
  dcada.Handle(t2.Event(EventKind::kRunStart), &out);
  shared.Handle(t1.Announce(0, Purpose::kNominal), &out);
  dcada.Handle(t2.Announce(0, Purpose::kNominal), &out);
  for (int step = 0; step < 5; ++step) {
    EXPECT_EQ(ActOn(shared, Obs(0, step, 0)).a, ActOn(dcada, Obs(0, step, 0)).a);
  }
}

TEST(RobotAgentTest, CandidateRolloutPerturbsOnlyTheDecidingRobot) {
  RobotAgent r0 = MakeAgent("dcada", 0);
  RobotAgent r1 = MakeAgent("dcada", 1);
  Team team;
  Outbox out;
  const auto start = team.Event(EventKind::kRunStart);
  const auto decide = team.Event(EventKind::kDecisionStart, 0, 8);
  const auto cand = team.Announce(0, Purpose::kCandidate, 0, 5);
  for (RobotAgent* r : {&r0, &r1}) {
    r->Handle(start, &out);
    r->Handle(decide, &out);
    r->Handle(cand, &out);
  }
  ASSERT_EQ(r0.candidate_noise(5).size(), r0.phi().size());
  EXPECT_EQ(r1.candidate_noise(5).size(), 0);  // robot 1 is not deciding

  // robot 0 acts with phi + sigma * eps_5, robot 1 with its own phi (zero)
  const Eigen::VectorXf eps = r0.candidate_noise(5);
  const auto sigma = static_cast<float>(config::LoadMethod("dcada").sigma);
  Eigen::VectorXf delta = sigma * eps;
  Eigen::VectorXf perturbed = r0.phi();
  perturbed += delta;
  EXPECT_EQ(ActOn(r0, Obs(0, 0, 0)).a, Expected(&perturbed, Obs(0, 0, 0)));
  EXPECT_EQ(ActOn(r1, Obs(0, 0, 1)).a, Expected(nullptr, Obs(0, 0, 1)));
  EXPECT_EQ(r0.phi().norm(), 0.0F);  // evaluating a candidate does not change phi
}

TEST(RobotAgentTest, AcceptedCandidateAddsExactlyAlphaSigmaEps) {
  RobotAgent agent = MakeAgent("dcada");
  const config::MethodParams m = config::LoadMethod("dcada");
  const auto step = static_cast<float>(m.alpha * m.sigma);
  Team team;
  Outbox out;
  agent.Handle(team.Event(EventKind::kRunStart), &out);
  std::uint32_t id = 0;
  for (int round = 0; round < 3; ++round) {
    agent.Handle(team.Event(EventKind::kDecisionStart, 0, m.candidates), &out);
    const int chosen = (3 * round + 2) % m.candidates;
    const Eigen::VectorXf eps = agent.candidate_noise(chosen);
    const Eigen::VectorXf before = agent.phi();
    Deliver(agent, DecisionWithReturns(team, 0, chosen, &id, m.candidates), &out);
    // expected: phi + round(step * eps) element by element
    ASSERT_EQ(agent.phi().size(), before.size());
    for (Eigen::Index k = 0; k < before.size(); ++k) {
      volatile float d = step * eps[k];
      const float expected = before[k] + d;
      ASSERT_EQ(agent.phi()[k], expected) << "round " << round << " k " << k;
    }
    EXPECT_GT((agent.phi() - before).norm(), 0.0F);
  }
  EXPECT_EQ(agent.stats().accepted_updates, 3U);
}

TEST(RobotAgentTest, RejectedOrOtherRobotsDecisionsKeepPhi) {
  RobotAgent agent = MakeAgent("dcada", 1);
  Team team;
  Outbox out;
  agent.Handle(team.Event(EventKind::kRunStart), &out);
  std::uint32_t id = 0;
  agent.Handle(team.Event(EventKind::kDecisionStart, 1, 8), &out);
  Deliver(agent, DecisionWithReturns(team, 1, protocol::kNone, &id, 8), &out);
  EXPECT_EQ(agent.phi().norm(), 0.0F);
  agent.Handle(team.Event(EventKind::kDecisionStart, 0, 8), &out);
  Deliver(agent, DecisionWithReturns(team, 0, 3, &id, 8), &out);
  EXPECT_EQ(agent.phi().norm(), 0.0F);
  EXPECT_EQ(agent.stats().accepted_updates, 0U);
  EXPECT_EQ(agent.stats().dropped(), 0U);
}

TEST(RobotAgentTest, EveryRobotChecksEveryDecisionAgainstTheReturns) {
  // robot `robot` given robot 0's decision saying `said`, where the returns make candidate 3
  // the best: whether it threw, and its phi after
  const auto decide = [](int robot, int said, bool with_returns) {
    RobotAgent agent = MakeAgent("dcada", robot);
    Team team;
    Outbox out;
    std::uint32_t id = 0;
    agent.Handle(team.Event(EventKind::kRunStart), &out);
    agent.Handle(team.Event(EventKind::kDecisionStart, 0, 8), &out);
    std::vector<AnyTeam> msgs = DecisionWithReturns(team, 0, 3, &id, 8);
    std::get<protocol::DecisionResult>(msgs.back()).accepted = said;
    if (!with_returns) {
      msgs.erase(msgs.begin(), msgs.end() - 1);
      std::get<protocol::DecisionResult>(msgs.back()).seq = 2;  // next after DecisionStart
    }
    bool threw = false;
    try {
      Deliver(agent, msgs, &out);
    } catch (const std::runtime_error&) {
      threw = true;
    }
    return std::make_pair(threw, agent.phi());
  };
  for (const int robot : {0, 2}) {
    SCOPED_TRACE(robot);
    const auto [agreed, phi] = decide(robot, 3, true);
    EXPECT_FALSE(agreed);
    EXPECT_EQ(phi.norm() > 0.0F, robot == 0);  // the deciding robot moved
    for (const int forged : {5, 0, protocol::kNone}) {
      SCOPED_TRACE(forged);
      const auto [threw, unmoved] = decide(robot, forged, true);
      EXPECT_TRUE(threw);
      EXPECT_EQ(unmoved.norm(), 0.0F);
    }
    // a decision with no evaluations before it
    const auto [threw, unmoved] = decide(robot, 3, false);
    EXPECT_TRUE(threw);
    EXPECT_EQ(unmoved.norm(), 0.0F);
  }
}

TEST(RobotAgentTest, PerturbEventAddsSigmaNoiseFromItsOwnStream) {
  for (int robot = 0; robot < 4; ++robot) {
    RobotAgent agent = MakeAgent("random_perturb", robot);
    Team team;
    Outbox out;
    agent.Handle(team.Event(EventKind::kRunStart), &out);
    agent.Handle(team.Event(EventKind::kPerturb), &out);
    core::Rng rng(kSeed, core::Stream::kPerturb, static_cast<std::uint64_t>(robot));
    const auto sigma = static_cast<float>(config::LoadMethod("random_perturb").sigma);
    for (Eigen::Index k = 0; k < agent.phi().size(); ++k) {
      volatile float d = sigma * static_cast<float>(rng.Normal());
      ASSERT_EQ(agent.phi()[k], 0.0F + d) << "robot " << robot << " k " << k;
    }
    EXPECT_EQ(agent.stats().perturbations, 1U);
  }
}

TEST(RobotAgentTest, TeamMessagesApplyInSequenceOrder) {
  Team team;
  std::vector<AnyTeam> msgs;
  std::uint32_t id = 0;
  const auto add = [&](const std::vector<AnyTeam>& more) {
    msgs.insert(msgs.end(), more.begin(), more.end());
  };
  msgs.emplace_back(team.Event(EventKind::kRunStart));
  msgs.emplace_back(team.Event(EventKind::kDecisionStart, 0, 8));
  add(DecisionWithReturns(team, 0, 4, &id, 8));
  msgs.emplace_back(team.Event(EventKind::kDecisionStart, 0, 8));
  add(DecisionWithReturns(team, 0, 1, &id, 8));
  msgs.emplace_back(team.Announce(id, Purpose::kNominal));
  const std::uint32_t nominal = id;
  const std::size_t accept_first = 2 + 2 * 9;  // the first decision's DecisionResult

  RobotAgent ordered = MakeAgent("dcada");
  RobotAgent shuffled = MakeAgent("dcada");
  Outbox out;
  const auto deliver = [&](RobotAgent& agent, const AnyTeam& m) {
    std::visit([&](const auto& x) { agent.Handle(x, &out); }, m);
  };
  for (const auto& m : msgs) deliver(ordered, m);
  // the same messages in a fixed shuffled order
  std::vector<std::size_t> order(msgs.size());
  std::iota(order.begin(), order.end(), 0);
  std::mt19937 gen(7);  // NOLINT(cert-msc51-cpp): the same shuffled order in every run
  std::shuffle(order.begin(), order.end(), gen);
  ASSERT_NE(order[0], 0U);
  for (const std::size_t k : order) deliver(shuffled, msgs[k]);
  EXPECT_EQ(shuffled.phi(), ordered.phi());
  EXPECT_GT(ordered.phi().norm(), 0.0F);
  EXPECT_GT(shuffled.stats().team_reordered, 0U);
  EXPECT_EQ(ActOn(shuffled, Obs(nominal, 0, 0)).a, ActOn(ordered, Obs(nominal, 0, 0)).a);

  // a repeated message is dropped, not applied twice
  ASSERT_TRUE(std::holds_alternative<protocol::DecisionResult>(msgs[accept_first]));
  deliver(shuffled, msgs[accept_first]);
  EXPECT_EQ(shuffled.stats().dropped_duplicate_team, 1U);
  EXPECT_EQ(shuffled.phi(), ordered.phi());
}

TEST(RobotAgentTest, EarlyObservationWaitsForItsAnnouncement) {
  RobotAgent agent = MakeAgent("shared");
  Team team;
  Outbox out;
  agent.Handle(team.Event(EventKind::kRunStart), &out);
  agent.Handle(Obs(0, 0, 0), &out);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(agent.stats().observations_deferred, 1U);
  agent.Handle(team.Announce(0, Purpose::kNominal), &out);
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(Row0(out[0]), Expected(nullptr, Obs(0, 0, 0)));

  // the answered step again (resent by the simulator) gets the same action again; a
  // wrong-sized observation is dropped
  const protocol::Action answered = std::get<protocol::Action>(out[0]);
  out.clear();
  agent.Handle(Obs(0, 0, 0), &out);
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(std::get<protocol::Action>(out[0]), answered);
  EXPECT_EQ(agent.stats().actions_resent, 1U);
  out.clear();
  protocol::Observation bad = Obs(0, 1, 0);
  bad.dim = 12;
  agent.Handle(bad, &out);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(agent.stats().dropped_stale, 0U);
  EXPECT_EQ(agent.stats().dropped_malformed, 1U);

  // a later step (steps 1..4 lost on a best-effort channel) is acted on; then 1..4 are stale
  agent.Handle(Obs(0, 5, 0), &out);
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(std::get<protocol::Action>(out[0]).step, 5);
  EXPECT_EQ(agent.stats().steps_skipped, 4U);
  out.clear();
  agent.Handle(Obs(0, 3, 0), &out);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(agent.stats().dropped_stale, 1U);
  agent.Handle(Obs(0, 5, 0), &out);  // the answered step: answered again
  EXPECT_EQ(out.size(), 1U);
  EXPECT_EQ(agent.stats().actions_resent, 2U);
  out.clear();
  agent.Handle(Obs(0, 6, 0), &out);
  EXPECT_EQ(out.size(), 1U);
  EXPECT_EQ(agent.stats().steps_skipped, 4U);
}

TEST(RobotAgentTest, RunStartResetsNormalisationAndEverythingElse) {
  RobotAgent agent = MakeAgent("obs_norm");
  std::vector<std::array<float, 2>> first, second;
  for (auto* actions : {&first, &second}) {
    Team team;
    Outbox out;
    agent.Handle(team.Event(EventKind::kRunStart), &out);
    EXPECT_EQ(agent.normalizer().count(), 0);
    for (double v : agent.normalizer().mean()) ASSERT_EQ(v, 0.0);
    agent.Handle(team.Announce(0, Purpose::kNominal), &out);
    for (int step = 0; step < 6; ++step) actions->push_back(ActOn(agent, Obs(0, step, 0)).a);
    EXPECT_EQ(agent.normalizer().count(), 6);
    agent.Handle(team.Event(EventKind::kRunEnd), &out);
    EXPECT_FALSE(agent.in_run());
    // after the run only a new RunStart is accepted
    agent.Handle(Obs(0, 6, 0), &out);
    EXPECT_TRUE(out.empty());
  }
  EXPECT_EQ(first, second);
  // normalised inputs differ from raw ones: the policy sees something else than shared's
  EXPECT_NE(first[3], Expected(nullptr, Obs(0, 3, 0)));
}

TEST(RobotAgentTest, NormalisationLearnsFromNominalEpisodesOnly) {
  RobotAgent agent = MakeAgent("obs_norm");
  Team team;
  Outbox out;
  agent.Handle(team.Event(EventKind::kRunStart), &out);
  agent.Handle(team.Announce(0, Purpose::kNominal), &out);
  for (int step = 0; step < 3; ++step) ActOn(agent, Obs(0, step, 0));
  const std::vector<double> mean = agent.normalizer().mean();
  // the same observation twice in an evaluation rollout gives the same action: no update
  agent.Handle(team.Announce(1, Purpose::kBaseline, 0), &out);
  const Acted a0 = ActOn(agent, At(Obs(1, 0, 0, 9), 3));
  agent.Handle(team.Announce(2, Purpose::kBaseline, 0), &out);
  const Acted a1 = ActOn(agent, At(Obs(2, 0, 0, 9), 4));
  EXPECT_EQ(a0.a, a1.a);
  EXPECT_EQ(agent.normalizer().count(), 3);
  EXPECT_EQ(agent.normalizer().mean(), mean);
}

TEST(RobotAgentTest, LocalFtSamplesOnGradientRolloutsAndUpdatesPhi) {
  RobotAgent agent = MakeAgent("local_ft");
  Team team;
  Outbox out;
  agent.Handle(team.Event(EventKind::kRunStart), &out);
  agent.Handle(team.Announce(0, Purpose::kNominal), &out);
  const Acted nominal = ActOn(agent, Obs(0, 0, 0));
  EXPECT_EQ(nominal.a, Expected(nullptr, Obs(0, 0, 0)));
  agent.Handle(team.Return(0, Purpose::kNominal, protocol::ReturnKind::kDiscountedPrefix, 1.0),
               &out);
  agent.Handle(team.Announce(1, Purpose::kGradient), &out);
  int differs = 0;
  for (int step = 0; step < 4; ++step) {
    const Acted a = ActOn(agent, At(Obs(1, step, 0), step + 1));
    differs += a.a != Expected(nullptr, Obs(1, step, 0)) ? 1 : 0;
  }
  EXPECT_EQ(differs, 4);  // sampled, not tanh(mean)
  EXPECT_EQ(agent.phi().norm(), 0.0F);
  agent.Handle(team.Return(1, Purpose::kGradient, protocol::ReturnKind::kDiscounted, 3.0), &out);
  EXPECT_GT(agent.phi().norm(), 0.0F);
  EXPECT_EQ(agent.stats().gradient_updates, 1U);
}

TEST(RobotAgentTest, EachRobotDrawsFromItsOwnStream) {
  RobotAgent r0 = MakeAgent("dcada", 0);
  RobotAgent r1 = MakeAgent("dcada", 1);
  Team t0, t1;
  Outbox out;
  r0.Handle(t0.Event(EventKind::kRunStart), &out);
  r1.Handle(t1.Event(EventKind::kRunStart), &out);
  r0.Handle(t0.Event(EventKind::kDecisionStart, 0, 8), &out);
  r1.Handle(t1.Event(EventKind::kDecisionStart, 1, 8), &out);
  EXPECT_NE(r0.candidate_noise(0), r1.candidate_noise(0));
  EXPECT_NE(r0.candidate_noise(0), r0.candidate_noise(1));
}

// a batch of `rows` rows of consecutive rollouts from `first`, row k drawn from seed + k
protocol::Observation Batch(std::uint32_t batch, std::uint32_t first, int rows, int step) {
  protocol::Observation o = Obs(first, step, 0);
  o.batch_id = batch;
  o.rows = rows;
  for (int k = 0; k < rows; ++k) {
    const protocol::Observation row = Obs(first, step, 0, 100 + static_cast<std::uint64_t>(k));
    o.rollout_id[static_cast<std::size_t>(k)] = first + static_cast<std::uint32_t>(k);
    std::copy(row.values.begin(), row.values.begin() + kObs, o.row(k));
  }
  return o;
}

protocol::Observation RowOf(const protocol::Observation& batch, int k) {
  protocol::Observation o = Obs(0, batch.step, 0);
  std::copy(batch.row(k), batch.row(k) + kObs, o.values.begin());
  return o;
}

TEST(RobotAgentTest, EachRowOfABatchRunsWithItsRolloutsTransform) {
  RobotAgent agent = MakeAgent("dcada", 0);
  Team team;
  Outbox out;
  agent.Handle(team.Event(EventKind::kRunStart), &out);
  agent.Handle(team.Announce(0, Purpose::kNominal), &out);
  const int m = config::LoadMethod("dcada").candidates;
  agent.Handle(team.Event(EventKind::kDecisionStart, 0, m), &out);
  agent.Handle(team.Announce(1, Purpose::kBaseline, 0), &out);
  agent.Handle(team.Announce(2, Purpose::kCandidate, 0, 3), &out);
  agent.Handle(team.Announce(3, Purpose::kCandidate, 0, 5), &out);
  ASSERT_TRUE(out.empty());
  const protocol::Observation obs = Batch(0, 0, 4, 0);
  agent.Handle(obs, &out);
  ASSERT_EQ(out.size(), 1U);
  const auto& a = std::get<protocol::Action>(out[0]);
  ASSERT_EQ(a.rows, 4);
  const auto sigma = static_cast<float>(config::LoadMethod("dcada").sigma);
  const std::array<int, 4> candidate = {-1, -1, 3, 5};
  for (int k = 0; k < 4; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    EXPECT_EQ(a.rollout_id[uk], uk);
    std::optional<Eigen::VectorXf> phi;
    if (candidate[uk] >= 0) phi = Eigen::VectorXf(sigma * agent.candidate_noise(candidate[uk]));
    const std::array<float, 2> expected = Expected(phi ? &*phi : nullptr, RowOf(obs, k));
    EXPECT_EQ(a.a[2 * uk], expected[0]) << "row " << k;
    EXPECT_EQ(a.a[2 * uk + 1], expected[1]) << "row " << k;
  }
  EXPECT_EQ(agent.stats().actions_sent, 4U);
  // candidate rows differ from the baseline row on the same observation
  protocol::Observation same = Batch(0, 1, 2, 1);
  std::copy(same.row(0), same.row(0) + kObs, same.row(1));
  out.clear();
  agent.Handle(same, &out);
  ASSERT_EQ(out.size(), 1U);
  const auto& b = std::get<protocol::Action>(out[0]);
  EXPECT_NE(std::make_pair(b.a[0], b.a[1]), std::make_pair(b.a[2], b.a[3]));
}

TEST(RobotAgentTest, ABatchWaitsForEveryRowsAnnouncementAndLaterBatchesDropEarlierRollouts) {
  RobotAgent agent = MakeAgent("shared", 0);
  Team team;
  Outbox out;
  agent.Handle(team.Event(EventKind::kRunStart), &out);
  agent.Handle(team.Announce(0, Purpose::kNominal), &out);
  agent.Handle(Batch(0, 0, 2, 0), &out);  // rollout 1 not yet announced
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(agent.stats().observations_deferred, 1U);
  agent.Handle(team.Announce(1, Purpose::kNominal), &out);
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(std::get<protocol::Action>(out[0]).rows, 2);
  // the next step: rollout 0 has ended, rollout 2 has joined
  agent.Handle(team.Announce(2, Purpose::kNominal), &out);
  protocol::Observation next = Batch(1, 1, 2, 1);
  next.rollout_id[1] = 2;
  agent.Handle(next, &out);
  EXPECT_EQ(out.size(), 2U);
  out.clear();
  agent.Handle(Batch(0, 0, 2, 0), &out);           // an earlier step
  protocol::Observation gone = Batch(2, 0, 1, 2);  // a later step with an ended rollout
  agent.Handle(gone, &out);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(agent.stats().dropped_stale, 2U);
  protocol::Observation bad = Batch(1, 2, 1, 3);
  bad.rows = protocol::kMaxBatch + 1;
  agent.Handle(bad, &out);
  bad.rows = 0;
  agent.Handle(bad, &out);
  EXPECT_EQ(agent.stats().dropped_malformed, 2U);
  EXPECT_TRUE(out.empty());
}

TEST(RobotAgentTest, ARunningRolloutKeepsTheTransformItWasAnnouncedWith) {
  RobotAgent agent = MakeAgent("dcada", 0);
  const config::MethodParams m = config::LoadMethod("dcada");
  Team team;
  Outbox out;
  agent.Handle(team.Event(EventKind::kRunStart), &out);
  agent.Handle(team.Announce(0, Purpose::kNominal), &out);  // runs on across the decision
  agent.Handle(team.Event(EventKind::kDecisionStart, 0, m.candidates), &out);
  agent.Handle(team.Announce(1, Purpose::kBaseline, 0), &out);
  agent.Handle(Batch(0, 0, 2, 0), &out);
  const Eigen::VectorXf eps = agent.candidate_noise(2);
  std::uint32_t id = 2;  // the candidates' rollouts: 2 .. M + 1
  // phi_0 moves to alpha * sigma * eps_2
  Deliver(agent, DecisionWithReturns(team, 0, 2, &id, m.candidates, /*baseline=*/false), &out);
  ASSERT_GT(agent.phi().norm(), 0.0F);
  const std::uint32_t next = id;
  agent.Handle(team.Announce(next, Purpose::kNominal), &out);  // a new episode, with the new phi
  out.clear();
  protocol::Observation obs = Batch(1, 0, 3, 1);  // rows 0, 1 and the new episode
  obs.rollout_id[2] = next;
  agent.Handle(obs, &out);
  ASSERT_EQ(out.size(), 1U);
  const auto& a = std::get<protocol::Action>(out[0]);
  ASSERT_EQ(a.rows, 3);
  const Eigen::VectorXf phi = agent.phi();
  const std::array<std::array<float, 2>, 3> expected = {Expected(nullptr, RowOf(obs, 0)),
                                                        Expected(nullptr, RowOf(obs, 1)),
                                                        Expected(&phi, RowOf(obs, 2))};
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(a.a[2 * k], expected[k][0]) << "row " << k;
    EXPECT_EQ(a.a[2 * k + 1], expected[k][1]) << "row " << k;
  }
  EXPECT_NE(expected[2], Expected(nullptr, RowOf(obs, 2)));  // the update makes a difference
  // once rollouts 0 and 1 have left, the kept copy is free for the next update
  out.clear();
  agent.Handle(Batch(1, next, 1, 2), &out);
  EXPECT_EQ(out.size(), 1U);
  EXPECT_EQ(agent.stats().dropped(), 0U);
}

}  // namespace
}  // namespace dcada::robot
