#include "coordinator/coordinator.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "common/core/rng.h"

namespace dcada::coord {
namespace {

constexpr std::uint64_t kDecisionTag = 0x44454349ULL;  // "DECI"
constexpr std::uint64_t kGradientTag = 0x47524144ULL;  // "GRAD"

[[noreturn]] void Invalid(config::Method method, const char* what) {
  std::string msg = "coordinator: method '";
  msg.append(config::MethodName(method)).append("': ").append(what);
  throw std::invalid_argument(msg);
}

}  // namespace

CoordinatorConfig CoordinatorConfig::From(const config::Experiment& experiment) {
  CoordinatorConfig c;
  c.run_seed = experiment.seed;
  c.budget = experiment.budget;
  c.horizon = experiment.env.common.horizon;
  c.method = experiment.method;
  return c;
}

int ShortRolloutSteps(int horizon, double fraction) {
  const long tc = std::lround(fraction * static_cast<double>(horizon));
  return static_cast<int>(std::max(1L, tc));
}

Coordinator::Coordinator(const CoordinatorConfig& config)
    : config_(config),
      schedule_(Schedule::kNominalOnly),
      tc_(0),
      interval_(std::max(config.method.update_interval, 1)),
      candidates_(config.method.candidates),
      eval_seeds_(std::max(config.method.eval_seeds, 1)),
      gamma_(config.method.gamma > 0.0 ? config.method.gamma : 1.0) {
  const config::MethodParams& m = config.method;
  if (config.horizon < 1) Invalid(m.kind, "horizon must be at least 1");
  switch (m.kind) {
    case config::Method::kDcada:
      schedule_ = Schedule::kDcAda;
      break;
    case config::Method::kRandomPerturb:
      schedule_ = Schedule::kRandomPerturb;
      break;
    case config::Method::kLocalFt:
      schedule_ = Schedule::kLocalFt;
      break;
    case config::Method::kShared:
    case config::Method::kObsNorm:
      break;
  }
  if (schedule_ != Schedule::kNominalOnly && m.update_interval < 1) {
    Invalid(m.kind, "update_interval must be at least 1");
  }
  if (schedule_ == Schedule::kDcAda && candidates_ < 1) {
    Invalid(m.kind, "candidates must be at least 1");
  }
  if (schedule_ == Schedule::kDcAda || schedule_ == Schedule::kLocalFt) {
    if (!(m.short_rollout_fraction > 0.0)) Invalid(m.kind, "short_rollout_fraction must be > 0");
    tc_ = ShortRolloutSteps(config.horizon, m.short_rollout_fraction);
  }
}

void Coordinator::Start(protocol::Outbox* out) {
  if (started_) return;
  started_ = true;
  SendEvent(protocol::EventKind::kRunStart, protocol::kNone, 0, 0, out);
  if (config_.budget == 0) {
    Finish(out);
  } else {
    LaunchNominal(out);
  }
}

void Coordinator::Handle(const protocol::RolloutReport& report, protocol::Outbox* out) {
  if (finished_ || !pending_active_ || report.rollout_id != pending_.rollout_id) {
    ++stats_.dropped_unexpected;
    return;
  }
  // a rollout runs at least one step and stops early only when its episode ended
  if (report.steps < 1 || report.steps > pending_.max_steps ||
      (report.steps < pending_.max_steps && !report.done)) {
    ++stats_.dropped_malformed;
    return;
  }
  pending_active_ = false;

  // log it and charge its steps to its purpose
  RolloutRecord rec;
  rec.rollout_id = pending_.rollout_id;
  rec.purpose = pending_.purpose;
  rec.round = pending_.round;
  rec.robot = pending_.robot;
  rec.candidate = pending_.candidate;
  rec.repeat = pending_.repeat;
  rec.seed = pending_.seed;
  rec.max_steps = pending_.max_steps;
  rec.truncated = !report.done && pending_.max_steps < pending_.length;
  rec.report = report;
  const auto steps = static_cast<std::uint64_t>(report.steps);
  log_.steps_used += steps;
  switch (pending_.purpose) {
    case protocol::Purpose::kNominal:
      log_.steps_nominal += steps;
      rec.episode = static_cast<std::int64_t>(log_.nominal_episodes++);
      if (rec.truncated) ++log_.truncated_episodes;
      break;
    case protocol::Purpose::kBaseline:
    case protocol::Purpose::kCandidate:
      log_.steps_evaluation += steps;
      rec.decision = static_cast<std::int64_t>(log_.decisions.size()) - 1;
      break;
    case protocol::Purpose::kGradient:
      log_.steps_gradient += steps;
      break;
  }
  log_.rollouts.push_back(rec);

  // the run ends as soon as the budget is spent
  if (log_.steps_used >= config_.budget) {
    Finish(out);
    return;
  }
  switch (rec.purpose) {
    case protocol::Purpose::kNominal:
      AfterNominal(rec, out);
      return;
    case protocol::Purpose::kBaseline:
    case protocol::Purpose::kCandidate:
      AfterEvaluation(rec, out);
      return;
    case protocol::Purpose::kGradient:
      Broadcast(&log_.rollouts.back(), protocol::ReturnKind::kDiscounted, rec.report.discounted_ret,
                out);
      LaunchNominal(out);
      return;
  }
}

void Coordinator::Launch(const Pending& rollout, std::int32_t prefix_steps, protocol::Outbox* out) {
  // announce on the team channel, then start the world; the last rollout is cut to the budget
  pending_ = rollout;
  pending_.rollout_id = next_rollout_id_++;
  const std::uint64_t remaining = config_.budget - log_.steps_used;
  pending_.max_steps = static_cast<std::int32_t>(
      std::min<std::uint64_t>(static_cast<std::uint64_t>(rollout.length), remaining));
  pending_active_ = true;
  protocol::RolloutAnnounce a;
  a.seq = next_seq_++;
  a.rollout_id = pending_.rollout_id;
  a.purpose = pending_.purpose;
  a.robot = pending_.robot;
  a.candidate = pending_.candidate;
  a.round = pending_.round;
  a.repeat = pending_.repeat;
  out->emplace_back(a);
  ++log_.team_messages;
  protocol::RolloutStart s;
  s.rollout_id = pending_.rollout_id;
  s.episode_seed = pending_.seed;
  s.max_steps = pending_.max_steps;
  s.prefix_steps = prefix_steps;
  s.gamma = gamma_;
  out->emplace_back(s);
}

void Coordinator::LaunchNominal(protocol::Outbox* out) {
  Pending p;
  p.purpose = protocol::Purpose::kNominal;
  p.round = static_cast<std::uint32_t>(log_.nominal_episodes);
  p.seed = core::EpisodeSeed(config_.run_seed, log_.nominal_episodes);
  p.length = config_.horizon;
  // local fine-tuning with CRN: the nominal episode's first Tc steps are the baseline
  const bool prefix = schedule_ == Schedule::kLocalFt && config_.method.crn;
  Launch(p, prefix ? tc_ : 0, out);
}

void Coordinator::AfterNominal(const RolloutRecord& rec, protocol::Outbox* out) {
  const bool due = log_.nominal_episodes % static_cast<std::uint64_t>(interval_) == 0;
  if (!due || schedule_ == Schedule::kNominalOnly) {
    LaunchNominal(out);
    return;
  }
  switch (schedule_) {
    case Schedule::kDcAda:
      round_ = static_cast<std::uint32_t>(log_.rounds++);
      decision_robot_ = 0;
      StartDecision(out);
      return;
    case Schedule::kRandomPerturb:
      SendEvent(protocol::EventKind::kPerturb, protocol::kNone,
                static_cast<std::uint32_t>(log_.perturbations++), 0, out);
      LaunchNominal(out);
      return;
    case Schedule::kLocalFt: {
      // CRN: the gradient rollout replays the nominal episode's seed, and its baseline is that
      // episode's discounted return over the same first Tc steps
      Pending p;
      p.purpose = protocol::Purpose::kGradient;
      p.round = static_cast<std::uint32_t>(rec.episode);
      p.length = tc_;
      if (config_.method.crn) {
        Broadcast(&log_.rollouts.back(), protocol::ReturnKind::kDiscountedPrefix,
                  rec.report.prefix_discounted_ret, out);
        p.seed = rec.seed;
      } else {
        p.seed = core::DeriveSeed(config_.run_seed, kGradientTag,
                                  static_cast<std::uint64_t>(rec.episode));
      }
      Launch(p, 0, out);
      return;
    }
    case Schedule::kNominalOnly:
      break;
  }
  LaunchNominal(out);
}

void Coordinator::StartDecision(protocol::Outbox* out) {
  DecisionRecord d;
  d.round = round_;
  d.robot = decision_robot_;
  log_.decisions.push_back(d);
  return_sums_.assign(static_cast<std::size_t>(candidates_ + 1), 0.0);
  eval_slot_ = 0;
  SendEvent(protocol::EventKind::kDecisionStart, decision_robot_, round_, candidates_, out);
  LaunchEvaluation(out);
}

std::uint64_t Coordinator::EvaluationSeed(std::int32_t candidate, std::uint32_t repeat) const {
  // the decision's seed derives from (run seed, round, robot); CRN shares it across the
  // baseline and all candidates, no CRN gives every rollout its own
  const std::uint64_t decision_seed = core::DeriveSeed(config_.run_seed, kDecisionTag, round_,
                                                       static_cast<std::uint64_t>(decision_robot_));
  if (config_.method.crn) return core::DeriveSeed(decision_seed, repeat);
  return core::DeriveSeed(decision_seed, repeat, static_cast<std::uint64_t>(candidate + 2));
}

void Coordinator::LaunchEvaluation(protocol::Outbox* out) {
  // slots: S baseline rollouts, then S per candidate
  const std::int32_t candidate = eval_slot_ / eval_seeds_ - 1;
  Pending p;
  p.purpose = candidate < 0 ? protocol::Purpose::kBaseline : protocol::Purpose::kCandidate;
  p.robot = decision_robot_;
  p.candidate = candidate;
  p.round = round_;
  p.repeat = static_cast<std::uint32_t>(eval_slot_ % eval_seeds_);
  p.seed = EvaluationSeed(candidate, p.repeat);
  p.length = tc_;
  Launch(p, 0, out);
}

void Coordinator::AfterEvaluation(const RolloutRecord& rec, protocol::Outbox* out) {
  Broadcast(&log_.rollouts.back(), protocol::ReturnKind::kTotal, rec.report.ret, out);
  return_sums_[static_cast<std::size_t>(rec.candidate + 1)] += rec.report.ret;
  if (++eval_slot_ < (candidates_ + 1) * eval_seeds_) {
    LaunchEvaluation(out);
  } else {
    Decide(out);
  }
}

void Coordinator::Decide(protocol::Outbox* out) {
  // m* = argmax_m R_m (ties: the lowest m); accept iff R_m* - R0 > tau (or always_best)
  const auto s = static_cast<double>(eval_seeds_);
  const double r0 = return_sums_[0] / s;
  std::int32_t best = 0;
  for (std::int32_t m = 1; m < candidates_; ++m) {
    if (return_sums_[static_cast<std::size_t>(m + 1)] / s >
        return_sums_[static_cast<std::size_t>(best + 1)] / s) {
      best = m;
    }
  }
  const double r_best = return_sums_[static_cast<std::size_t>(best + 1)] / s;
  const bool accept = config_.method.always_accept || r_best - r0 > config_.method.accept_margin;
  DecisionRecord& d = log_.decisions.back();
  d.baseline_return = r0;
  d.best_candidate = best;
  d.best_return = r_best;
  d.accepted = accept ? best : protocol::kNone;
  d.complete = true;
  if (accept) ++log_.accepted_updates[static_cast<std::size_t>(decision_robot_)];
  protocol::DecisionResult r;
  r.seq = next_seq_++;
  r.round = round_;
  r.robot = decision_robot_;
  r.accepted = d.accepted;
  out->emplace_back(r);
  ++log_.team_messages;
  // coordinate-wise: the next robot, or back to nominal episodes
  if (++decision_robot_ < protocol::kNumRobots) {
    StartDecision(out);
  } else {
    LaunchNominal(out);
  }
}

void Coordinator::Broadcast(RolloutRecord* rec, protocol::ReturnKind kind, double value,
                            protocol::Outbox* out) {
  protocol::RolloutReturn r;
  r.seq = next_seq_++;
  r.rollout_id = rec->rollout_id;
  r.purpose = rec->purpose;
  r.kind = kind;
  r.value = value;
  out->emplace_back(r);
  rec->return_broadcast = true;
  ++log_.returns_broadcast;
  ++log_.team_messages;
}

void Coordinator::SendEvent(protocol::EventKind kind, std::int32_t robot, std::uint32_t round,
                            std::int32_t count, protocol::Outbox* out) {
  protocol::TeamEvent e;
  e.seq = next_seq_++;
  e.kind = kind;
  e.robot = robot;
  e.round = round;
  e.count = count;
  out->emplace_back(e);
  ++log_.team_messages;
}

void Coordinator::Finish(protocol::Outbox* out) {
  if (finished_) return;
  finished_ = true;
  SendEvent(protocol::EventKind::kRunEnd, protocol::kNone, 0, 0, out);
}

}  // namespace dcada::coord
