#include "coordinator/coordinator.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/core/rng.h"
#include "common/protocol/decision_rule.h"

namespace dcada::coord {

static_assert(config::kMaxBatch == protocol::kMaxBatch);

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
  c.max_batch = experiment.max_batch;
  c.checkpoint_episodes = experiment.checkpoint_episodes;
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
      gamma_(config.method.gamma > 0.0 ? config.method.gamma : 1.0),
      max_batch_(config.max_batch) {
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
  if (config.checkpoint_episodes < 0) Invalid(m.kind, "checkpoint_episodes must be >= 0");
  if (max_batch_ < 1 || max_batch_ > protocol::kMaxBatch) {
    Invalid(m.kind, "max_batch must be in [1, 16]");
  }
  // observation statistics learn from every step, and a gradient rollout's update changes the
  // next rollout's transform: these methods run one rollout at a time
  if (m.normalize_obs || schedule_ == Schedule::kLocalFt) max_batch_ = 1;
}

void Coordinator::Start(protocol::Outbox* out) {
  if (started_) return;
  started_ = true;
  SendEvent(protocol::EventKind::kRunStart, protocol::kNone, 0, 0, out);
  if (config_.budget == 0) {
    Finish(out);
  } else {
    Plan(out);
  }
}

void Coordinator::Handle(const protocol::RolloutReport& report, protocol::Outbox* out) {
  if (finished_) {
    ++stats_.dropped_unexpected;  // after the run nothing is used
    return;
  }
  // a report of a running rollout, once (started rollouts have consecutive ids)
  Pending* p = nullptr;
  if (!started_rollouts_.empty()) {
    const std::uint32_t first = started_rollouts_.front().rollout_id;
    const std::uint32_t index = report.rollout_id - first;
    if (report.rollout_id >= first && index < started_rollouts_.size()) {
      p = &started_rollouts_[index];
    }
  }
  if (p == nullptr || p->reported) {
    // the same report again is dropped; anything else about a rollout that is not running is a
    // sender that is not the run's simulator (docs/SECURITY.md §Checked senders)
    const protocol::RolloutReport* known = p != nullptr ? &p->report : nullptr;
    if (known == nullptr && report.rollout_id < log_.rollouts.size() &&
        log_.rollouts[report.rollout_id].rollout_id == report.rollout_id) {
      known = &log_.rollouts[report.rollout_id].report;
    }
    if (known == nullptr) {
      throw std::runtime_error("coordinator: a report for rollout " +
                               std::to_string(report.rollout_id) +
                               ", which was never started; stopping the run");
    }
    if (!(*known == report)) {
      throw std::runtime_error("coordinator: a second, conflicting report for rollout " +
                               std::to_string(report.rollout_id) + "; stopping the run");
    }
    ++stats_.dropped_unexpected;
    return;
  }
  // it ran what was started: its seed and limit, at least one step, and it stopped early only
  // when its episode ended
  if (report.episode_seed != p->seed || report.max_steps != p->max_steps || report.steps < 1 ||
      report.steps > p->max_steps || (report.steps < p->max_steps && !report.done)) {
    throw std::runtime_error(
        "coordinator: the report for rollout " + std::to_string(report.rollout_id) +
        " does not match what was started (seed " + std::to_string(report.episode_seed) +
        ", max_steps " + std::to_string(report.max_steps) + ", steps " +
        std::to_string(report.steps) + (report.done ? ", done" : ", not done") +
        "; started: seed " + std::to_string(p->seed) + ", max_steps " +
        std::to_string(p->max_steps) + "); stopping the run");
  }
  p->reported = true;
  p->report = report;
  --running_;
  const bool evaluation =
      p->purpose == protocol::Purpose::kBaseline || p->purpose == protocol::Purpose::kCandidate;
  if (evaluation) {
    eval_returns_[static_cast<std::size_t>((p->candidate + 1) * eval_seeds_) + p->repeat] =
        report.ret;
    ++eval_reported_;
  }
  // log in schedule order
  while (!finished_ && !started_rollouts_.empty() && started_rollouts_.front().reported) {
    const Pending done = started_rollouts_.front();
    started_rollouts_.pop_front();
    unlogged_steps_ -= static_cast<std::uint64_t>(done.max_steps);
    Process(done, out);
  }
  if (finished_) return;
  MaybeDecide(out);
  Plan(out);
}

void Coordinator::MaybeDecide(protocol::Outbox* out) {
  if (next_ != Next::kDecide || eval_reported_ < (candidates_ + 1) * eval_seeds_) return;
  // the sequential schedule decides unless the budget runs out by the last evaluation; while
  // everything started fits the budget with a step to spare that cannot happen, otherwise
  // (a rollout cut to the budget) wait until every report is logged
  if (!started_rollouts_.empty() && log_.steps_used + unlogged_steps_ >= config_.budget) return;
  Decide(out);
}

void Coordinator::Process(const Pending& p, protocol::Outbox* out) {
  // log it and charge its steps to its purpose
  RolloutRecord rec;
  rec.rollout_id = p.rollout_id;
  rec.purpose = p.purpose;
  rec.round = p.round;
  rec.robot = p.robot;
  rec.candidate = p.candidate;
  rec.repeat = p.repeat;
  rec.seed = p.seed;
  rec.max_steps = p.max_steps;
  rec.truncated = !p.report.done && p.max_steps < p.length;
  rec.report = p.report;
  const auto steps = static_cast<std::uint64_t>(p.report.steps);
  log_.steps_used += steps;
  switch (p.purpose) {
    case protocol::Purpose::kNominal:
      log_.steps_nominal += steps;
      rec.episode = static_cast<std::int64_t>(log_.nominal_episodes++);
      if (rec.truncated) ++log_.truncated_episodes;
      break;
    case protocol::Purpose::kBaseline:
    case protocol::Purpose::kCandidate:
      log_.steps_evaluation += steps;
      rec.decision = p.decision;
      break;
    case protocol::Purpose::kGradient:
      log_.steps_gradient += steps;
      break;
  }
  log_.rollouts.push_back(rec);
  RolloutRecord& logged = log_.rollouts.back();

  // the run ends as soon as the budget is spent
  if (log_.steps_used >= config_.budget) {
    Finish(out);
    return;
  }
  switch (p.purpose) {
    case protocol::Purpose::kNominal:
      // local fine-tuning with CRN: the due episode's first Tc steps are the gradient
      // rollout's baseline
      if (schedule_ == Schedule::kLocalFt && config_.method.crn && Due(log_.nominal_episodes)) {
        Broadcast(p, protocol::ReturnKind::kDiscountedPrefix, p.report.prefix_discounted_ret, out);
        logged.return_broadcast = true;
      }
      return;
    case protocol::Purpose::kBaseline:
    case protocol::Purpose::kCandidate:
      // sent already if its decision was made before it was logged (Decide)
      if (!p.return_sent) Broadcast(p, protocol::ReturnKind::kTotal, p.report.ret, out);
      logged.return_broadcast = true;
      return;
    case protocol::Purpose::kGradient:
      Broadcast(p, protocol::ReturnKind::kDiscounted, p.report.discounted_ret, out);
      logged.return_broadcast = true;
      return;
  }
}

bool Coordinator::Due(std::uint64_t nominal_episodes) const {
  return schedule_ != Schedule::kNominalOnly &&
         nominal_episodes % static_cast<std::uint64_t>(interval_) == 0;
}

Coordinator::Pending Coordinator::NextRollout() const {
  Pending p;
  switch (next_) {
    case Next::kNominal:
    case Next::kPerturb:  // the perturbation goes out just before this episode starts
      p.purpose = protocol::Purpose::kNominal;
      p.round = static_cast<std::uint32_t>(planned_nominal_);
      p.seed = core::EpisodeSeed(config_.run_seed, planned_nominal_);
      p.length = config_.horizon;
      // local fine-tuning with CRN: the nominal episode's first Tc steps are the baseline
      if (schedule_ == Schedule::kLocalFt && config_.method.crn) p.prefix_steps = tc_;
      break;
    case Next::kEvaluation: {
      // slots: S baseline rollouts, then S per candidate
      const std::int32_t candidate = eval_slot_ / eval_seeds_ - 1;
      p.purpose = candidate < 0 ? protocol::Purpose::kBaseline : protocol::Purpose::kCandidate;
      p.robot = decision_robot_;
      p.candidate = candidate;
      p.repeat = static_cast<std::uint32_t>(eval_slot_ % eval_seeds_);
      p.length = tc_;
      break;
    }
    case Next::kGradient: {
      // CRN: the gradient rollout replays the last nominal episode's seed (its baseline is that
      // episode's discounted return over the same first Tc steps)
      const std::uint64_t episode = planned_nominal_ - 1;
      p.purpose = protocol::Purpose::kGradient;
      p.round = static_cast<std::uint32_t>(episode);
      p.length = tc_;
      p.seed = config_.method.crn ? core::EpisodeSeed(config_.run_seed, episode)
                                  : core::DeriveSeed(config_.run_seed, kGradientTag, episode);
      break;
    }
    case Next::kDecide:
      break;
  }
  return p;
}

void Coordinator::Plan(protocol::Outbox* out) {
  // start the schedule's next rollouts while they need nothing still running, fit the budget
  // and max_batch; they go to the simulator as one group
  std::size_t group = 0;
  while (!finished_ && running_ < max_batch_ && next_ != Next::kDecide) {
    // a checkpoint waits until nothing runs (so its position does not depend on timing)
    if (CheckpointDue()) {
      if (!started_rollouts_.empty()) break;
      SendCheckpoint(out);
    }
    Pending p = NextRollout();
    const std::uint64_t remaining = config_.budget - log_.steps_used;
    const auto length = static_cast<std::uint64_t>(p.length);
    // with a step to spare, so that no rollout started beside others can end the run
    const bool fits = unlogged_steps_ + length < remaining;
    if (!fits && !started_rollouts_.empty()) break;  // wait until nothing runs, then cut it
    if (next_ == Next::kPerturb) {
      SendEvent(protocol::EventKind::kPerturb, protocol::kNone,
                static_cast<std::uint32_t>(log_.perturbations++), 0, out);
      next_ = Next::kNominal;
    }
    if (next_ == Next::kEvaluation) {
      if (!decision_started_) StartDecision(out);
      p.round = round_;
      p.seed = EvaluationSeed(p.candidate, p.repeat);
      p.decision = static_cast<std::int64_t>(log_.decisions.size()) - 1;
    }
    p.rollout_id = next_rollout_id_++;
    p.max_steps = static_cast<std::int32_t>(std::min(length, remaining - unlogged_steps_));
    protocol::RolloutAnnounce a;
    a.seq = next_seq_++;
    a.rollout_id = p.rollout_id;
    a.purpose = p.purpose;
    a.robot = p.robot;
    a.candidate = p.candidate;
    a.round = p.round;
    a.repeat = p.repeat;
    out->emplace_back(a);
    ++log_.team_messages;
    started_rollouts_.push_back(p);
    unlogged_steps_ += static_cast<std::uint64_t>(p.max_steps);
    ++running_;
    ++group;
    Advance();
    // the rollout cut to the budget is the run's last; a gradient update follows its rollout
    if (!fits || p.purpose == protocol::Purpose::kGradient) break;
  }
  if (group == 0) return;
  // the group is the newest of the rollouts not yet logged
  const std::uint32_t batch_id = next_batch_id_++;
  for (auto it = started_rollouts_.end() - static_cast<std::ptrdiff_t>(group);
       it != started_rollouts_.end(); ++it) {
    const Pending& p = *it;
    protocol::RolloutStart st;
    st.rollout_id = p.rollout_id;
    st.episode_seed = p.seed;
    st.max_steps = p.max_steps;
    st.prefix_steps = p.prefix_steps;
    st.gamma = gamma_;
    st.batch_id = batch_id;
    st.batch_size = static_cast<std::int32_t>(group);
    out->emplace_back(st);
  }
}

void Coordinator::Advance() {
  // the schedule's cursor past the rollout just started
  switch (next_) {
    case Next::kNominal:
      ++planned_nominal_;
      if (!Due(planned_nominal_)) return;
      switch (schedule_) {
        case Schedule::kDcAda:
          next_ = Next::kEvaluation;
          decision_started_ = false;
          decision_robot_ = 0;
          eval_slot_ = 0;
          return;
        case Schedule::kRandomPerturb:
          next_ = Next::kPerturb;
          return;
        case Schedule::kLocalFt:
          next_ = Next::kGradient;
          return;
        case Schedule::kNominalOnly:
          return;
      }
      return;
    case Next::kEvaluation:
      if (++eval_slot_ == (candidates_ + 1) * eval_seeds_) next_ = Next::kDecide;
      return;
    case Next::kGradient:
      next_ = Next::kNominal;
      return;
    case Next::kDecide:
    case Next::kPerturb:
      return;
  }
}

void Coordinator::StartDecision(protocol::Outbox* out) {
  round_ = decision_robot_ == 0 ? static_cast<std::uint32_t>(log_.rounds++) : round_;
  decision_started_ = true;
  DecisionRecord d;
  d.round = round_;
  d.robot = decision_robot_;
  log_.decisions.push_back(d);
  eval_returns_.assign(static_cast<std::size_t>((candidates_ + 1) * eval_seeds_), 0.0);
  eval_reported_ = 0;
  SendEvent(protocol::EventKind::kDecisionStart, decision_robot_, round_, candidates_, out);
}

std::uint64_t Coordinator::EvaluationSeed(std::int32_t candidate, std::uint32_t repeat) const {
  // the decision's seed derives from (run seed, round, robot); CRN shares it across the
  // baseline and all candidates, no CRN gives every rollout its own
  const std::uint64_t decision_seed = core::DeriveSeed(config_.run_seed, kDecisionTag, round_,
                                                       static_cast<std::uint64_t>(decision_robot_));
  if (config_.method.crn) return core::DeriveSeed(decision_seed, repeat);
  return core::DeriveSeed(decision_seed, repeat, static_cast<std::uint64_t>(candidate + 2));
}

void Coordinator::Decide(protocol::Outbox* out) {
  // every evaluation's return goes out before the decision, so that each robot can check the
  // decision against them (an evaluation reported while an earlier rollout still runs is logged
  // later; its record notes the return then)
  const auto decision = static_cast<std::int64_t>(log_.decisions.size()) - 1;
  for (Pending& p : started_rollouts_) {
    if (p.decision != decision || p.return_sent) continue;
    Broadcast(p, protocol::ReturnKind::kTotal, p.report.ret, out);
    p.return_sent = true;
  }
  // R_m from the returns in slot order (S baseline rollouts, then S per candidate); m* =
  // argmax_m R_m (ties: the lowest m); accept iff R_m* - R0 > tau (or always_accept)
  const protocol::DecisionOutcome o =
      protocol::Decide(eval_returns_, candidates_, eval_seeds_, config_.method.accept_margin,
                       config_.method.always_accept);
  const bool accept = o.accepted != protocol::kNone;
  DecisionRecord& d = log_.decisions.back();
  d.baseline_return = o.baseline_return;
  d.best_candidate = o.best;
  d.best_return = o.best_return;
  d.accepted = o.accepted;
  d.complete = true;
  if (accept) ++log_.accepted_updates[static_cast<std::size_t>(decision_robot_)];
  protocol::DecisionResult r;
  r.seq = next_seq_++;
  r.round = round_;
  r.robot = decision_robot_;
  r.accepted = d.accepted;
  out->emplace_back(r);
  ++log_.team_messages;
  // coordinate-wise: the next robot's decision, or back to nominal episodes
  decision_started_ = false;
  eval_slot_ = 0;
  if (++decision_robot_ < protocol::kNumRobots) {
    next_ = Next::kEvaluation;
  } else {
    next_ = Next::kNominal;
  }
}

void Coordinator::Broadcast(const Pending& p, protocol::ReturnKind kind, double value,
                            protocol::Outbox* out) {
  protocol::RolloutReturn r;
  r.seq = next_seq_++;
  r.rollout_id = p.rollout_id;
  r.purpose = p.purpose;
  r.kind = kind;
  r.value = value;
  out->emplace_back(r);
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

bool Coordinator::CheckpointDue() const {
  const auto every = static_cast<std::uint64_t>(config_.checkpoint_episodes);
  return every > 0 && (next_ == Next::kNominal || next_ == Next::kPerturb) &&
         planned_nominal_ > 0 && planned_nominal_ % every == 0 &&
         checkpointed_at_ != planned_nominal_;
}

void Coordinator::SendCheckpoint(protocol::Outbox* out) {
  checkpointed_at_ = planned_nominal_;
  CheckpointRecord c;
  c.index = static_cast<std::uint32_t>(log_.checkpoints.size() + 1);
  c.seq = next_seq_;
  c.rollouts = log_.rollouts.size();
  c.decisions = log_.decisions.size();
  c.steps_used = log_.steps_used;
  c.nominal_episodes = log_.nominal_episodes;
  log_.checkpoints.push_back(c);
  protocol::TeamEvent e;
  e.seq = next_seq_++;
  e.kind = protocol::EventKind::kCheckpoint;
  e.robot = protocol::kNone;
  e.round = c.index;
  e.count = static_cast<std::int32_t>(log_.nominal_episodes);
  out->emplace_back(e);  // not one of the method's team messages
}

protocol::Outbox Coordinator::ResumeAt(std::uint32_t checkpoint,
                                       const std::vector<protocol::RolloutReport>& reports) {
  if (started_) throw std::logic_error("coordinator: ResumeAt on a started coordinator");
  if (checkpoint == 0) throw std::invalid_argument("coordinator: checkpoints count from 1");
  protocol::Outbox out;
  Start(&out);
  std::size_t scanned = 0;
  std::size_t next = 0;
  for (;;) {
    for (; scanned < out.size(); ++scanned) {
      const auto* e = std::get_if<protocol::TeamEvent>(&out[scanned]);
      if (e != nullptr && e->kind == protocol::EventKind::kCheckpoint && e->round == checkpoint) {
        return {out.begin() + static_cast<std::ptrdiff_t>(scanned + 1), out.end()};
      }
    }
    if (finished_) {
      throw std::runtime_error("coordinator: the run ends before checkpoint " +
                               std::to_string(checkpoint));
    }
    if (next == reports.size()) {
      throw std::runtime_error("coordinator: the journal has " + std::to_string(reports.size()) +
                               " reports, which end before checkpoint " +
                               std::to_string(checkpoint));
    }
    Handle(reports[next++], &out);
  }
}

void Coordinator::Finish(protocol::Outbox* out) {
  if (finished_) return;
  finished_ = true;
  SendEvent(protocol::EventKind::kRunEnd, protocol::kNone, 0, 0, out);
}

}  // namespace dcada::coord
