#include "robot_agent/robot_agent.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "common/core/bytes.h"
#include "common/nn/tanh_gaussian.h"
#include "common/protocol/decision_rule.h"

namespace dcada::robot {
namespace {

bool UsesTransform(const config::MethodParams& m) {
  using config::Method;
  return m.kind == Method::kDcada || m.kind == Method::kRandomPerturb || m.kind == Method::kLocalFt;
}

}  // namespace

std::uint64_t RobotStats::dropped() const {
  return dropped_wrong_robot + dropped_stale + dropped_duplicate_team + dropped_malformed +
         dropped_idle;
}

RobotAgent::RobotAgent(const RobotConfig& config, const nn::Policy& policy)
    : config_(config),
      policy_(policy),
      uses_transform_(UsesTransform(config.method)),
      candidates_(config.method.kind == config::Method::kDcada ? config.method.candidates : 0),
      sigma_(static_cast<float>(config.method.sigma)),
      step_(static_cast<float>(config.method.alpha * config.method.sigma)),
      transform_(policy.arch().obs_dim),
      candidate_(static_cast<std::size_t>(std::max(candidates_, 0)),
                 nn::Transform(policy.arch().obs_dim)),
      normalizer_(policy.arch().obs_dim),
      perturb_rng_(config.run_seed, core::Stream::kPerturb,
                   static_cast<std::uint64_t>(config.robot)),
      action_rng_(config.run_seed, core::Stream::kAction, static_cast<std::uint64_t>(config.robot)),
      input_(static_cast<std::size_t>(policy.arch().obs_dim)),
      inputs_(static_cast<std::size_t>(protocol::kMaxBatch * policy.arch().obs_dim)) {
  policy_.ReserveBatch(protocol::kMaxBatch);
  if (config.robot < 0 || config.robot >= protocol::kNumRobots) {
    std::string msg = "robot index ";
    msg.append(std::to_string(config.robot)).append(" is outside [0, 4)");
    throw std::invalid_argument(msg);
  }
  if (policy.arch().obs_dim > protocol::kMaxObsDim) {
    throw std::invalid_argument("policy obs_dim exceeds protocol::kMaxObsDim");
  }
  // the announced rollouts of the running batch and of the next one
  bound_.reserve(4 * static_cast<std::size_t>(protocol::kMaxBatch));
  const Eigen::Index p = transform_.num_params();
  noise_ = Eigen::MatrixXf::Zero(p, std::max(candidates_, 0));
  scratch_noise_ = Eigen::VectorXf::Zero(p);
  delta_ = Eigen::VectorXf::Zero(p);
  if (config.method.kind == config::Method::kLocalFt) {
    FineTuneParams ft;
    ft.learning_rate = static_cast<float>(config.method.learning_rate);
    ft.grad_clip = static_cast<float>(config.method.grad_clip);
    ft.entropy_coef = config.method.entropy_coef;
    ft.grad_steps = config.method.grad_steps_per_episode;
    tuner_ = std::make_unique<LocalFineTuner>(policy, transform_.num_params(), ft);
  }
}

Eigen::VectorXf RobotAgent::candidate_noise(int m) const {
  if (!deciding_ || m < 0 || m >= candidates_) return {};
  return noise_.col(m);
}

// ---------------------------------------------------------------------------------------------
// world channel

void RobotAgent::Handle(const protocol::Observation& obs, protocol::Outbox* out) {
  if (obs.robot != config_.robot) {
    ++stats_.dropped_wrong_robot;
    return;
  }
  if (!in_run_ && ended_) {
    ++stats_.dropped_idle;
    return;
  }
  if (obs.dim != policy_.arch().obs_dim || obs.rows < 1 || obs.rows > protocol::kMaxBatch) {
    ++stats_.dropped_malformed;
    return;
  }
  Receive(obs, /*retry=*/false, out);
}

const RobotAgent::Binding* RobotAgent::Find(std::uint32_t rollout_id) const {
  for (const Binding& b : bound_) {
    if (b.rollout_id == rollout_id) return &b;
  }
  return nullptr;
}

void RobotAgent::Receive(const protocol::Observation& obs, bool retry, protocol::Outbox* out) {
  // the step answered last, observed again (the simulator resent it: our action or its
  // observation was lost): the same action again, not computed twice
  if (has_last_action_ && obs.step == last_action_.step && obs.step == next_step_ - 1 &&
      obs.rows == last_action_.rows &&
      std::equal(obs.rollout_id.begin(), obs.rollout_id.begin() + obs.rows,
                 last_action_.rollout_id.begin())) {
    out->emplace_back(last_action_);
    ++stats_.actions_resent;
    return;
  }
  if (obs.step < next_step_) {
    ++stats_.dropped_stale;
    return;
  }
  // every row's rollout must be announced: a newer one waits for its announcement, an older one
  // (no longer bound) is stale
  for (int k = 0; k < obs.rows; ++k) {
    const std::uint32_t id = obs.rollout_id[static_cast<std::size_t>(k)];
    if (Find(id) != nullptr) continue;
    if (!newest_announced_ || id > *newest_announced_) {
      if (!retry) {
        if (deferred_) ++stats_.dropped_stale;  // only the newest early observation waits
        ++stats_.observations_deferred;
      }
      deferred_ = obs;
    } else {
      ++stats_.dropped_stale;
    }
    return;
  }
  Act(obs, out);
}

void RobotAgent::Act(const protocol::Observation& obs, protocol::Outbox* out) {
  // a rollout older than the newest row that is no longer a row has ended (worlds only leave,
  // and new ones join with newer ids)
  const auto* ids = obs.rollout_id.data();
  const std::uint32_t newest = ids[obs.rows - 1];
  std::erase_if(bound_, [&](const Binding& b) {
    return b.rollout_id < newest && !std::binary_search(ids, ids + obs.rows, b.rollout_id);
  });
  protocol::Action& action =
      std::get<protocol::Action>(out->emplace_back(std::in_place_type<protocol::Action>));
  action.batch_id = obs.batch_id;
  action.step = obs.step;
  action.robot = config_.robot;
  action.rows = obs.rows;
  // each row: own observation -> (normalise) -> g_phi of its rollout -> the policy's input
  const int dim = obs.dim;
  bool sampled = false;
  for (int k = 0; k < obs.rows; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    const Binding& b = *Find(obs.rollout_id[uk]);
    action.rollout_id[uk] = b.rollout_id;
    const float* row = obs.row(k);
    std::copy(row, row + dim, input_.begin());
    if (config_.method.normalize_obs) {
      // statistics learn from nominal episodes only, so all rollouts of a decision (or a
      // gradient rollout and its CRN baseline) see the same normalisation
      if (b.purpose == protocol::Purpose::kNominal) normalizer_.Update(input_.data());
      normalizer_.Normalize(input_.data());
    }
    float* x = inputs_.data() + uk * static_cast<std::size_t>(dim);
    if (uses_transform_) {
      b.transform->Apply(input_.data(), x);
    } else {
      std::copy(input_.begin(), input_.end(), x);
    }
    if (b.purpose == protocol::Purpose::kGradient && tuner_ != nullptr) {
      // gradient rollouts sample u ~ N(mean, sigma) and record it with the transform's input
      const nn::PolicyOutput po = policy_.Forward(x);
      const nn::TanhSample s = nn::Sample(po.mean, po.log_std, action_rng_);
      tuner_->Record(input_.data(), s.u);
      action.a[2 * uk] = s.action[0];
      action.a[2 * uk + 1] = s.action[1];
      sampled = true;
    }
  }
  // the frozen policy for every row at once (each row's bits are those of one Act); rows with
  // a sampled action (gradient rollouts, which run alone) are left as they are
  if (!sampled) {
    policy_.ActBatch(inputs_.data(), obs.rows, dim, action.a.data());
  } else {
    for (int k = 0; k < obs.rows; ++k) {
      const auto uk = static_cast<std::size_t>(k);
      if (Find(obs.rollout_id[uk])->purpose == protocol::Purpose::kGradient) continue;
      policy_.Act(inputs_.data() + uk * static_cast<std::size_t>(dim), action.a.data() + 2 * uk);
    }
  }
  // a policy that outputs NaN or an infinity must fail the run, not be dropped downstream
  for (int k = 0; k < 2 * obs.rows; ++k) {
    const float value = action.a[static_cast<std::size_t>(k)];
    if (std::isfinite(value)) continue;
    throw std::runtime_error(
        "robot " + std::to_string(config_.robot) + ": the policy gave a non-finite action (" +
        (std::isnan(value) ? "nan" : (value > 0 ? "inf" : "-inf")) + ") for rollout " +
        std::to_string(action.rollout_id[static_cast<std::size_t>(k / 2)]) + " at simulator step " +
        std::to_string(obs.step));
  }
  stats_.actions_sent += static_cast<std::uint64_t>(obs.rows);
  last_action_ = action;
  has_last_action_ = true;
  // a later step than expected: the observations between were lost (a best-effort world
  // channel); the simulator has applied its fallback for them
  stats_.steps_skipped += static_cast<std::uint64_t>(obs.step - next_step_);
  next_step_ = obs.step + 1;
}

// ---------------------------------------------------------------------------------------------
// team channel: applied in seq order

void RobotAgent::Handle(const protocol::RolloutAnnounce& msg, protocol::Outbox* out) {
  Enqueue(msg, msg.seq, out);
}
void RobotAgent::Handle(const protocol::RolloutReturn& msg, protocol::Outbox* out) {
  Enqueue(msg, msg.seq, out);
}
void RobotAgent::Handle(const protocol::DecisionResult& msg, protocol::Outbox* out) {
  Enqueue(msg, msg.seq, out);
}
void RobotAgent::Handle(const protocol::TeamEvent& msg, protocol::Outbox* out) {
  Enqueue(msg, msg.seq, out);
}

void RobotAgent::Enqueue(const TeamMessage& msg, std::uint32_t seq, protocol::Outbox* out) {
  const auto* event = std::get_if<protocol::TeamEvent>(&msg);
  const bool run_start = event != nullptr && event->kind == protocol::EventKind::kRunStart;
  if (!in_run_) {
    // outside a run only seq 0 = RunStart begins one; before the first run, early messages wait
    if (!(run_start && seq == 0)) {
      if (ended_) {
        ++stats_.dropped_idle;
      } else {
        held_.emplace_back(seq, msg);
        ++stats_.team_reordered;
      }
      return;
    }
  } else if (seq < next_seq_) {
    ++stats_.dropped_duplicate_team;
    return;
  } else if (seq > next_seq_) {
    held_.emplace_back(seq, msg);
    ++stats_.team_reordered;
    return;
  }
  Apply(msg, out);
  next_seq_ = seq + 1;
  // then whatever was waiting for this one
  while (in_run_) {
    const auto it = std::find_if(held_.begin(), held_.end(),
                                 [&](const auto& h) { return h.first == next_seq_; });
    if (it == held_.end()) break;
    const TeamMessage next = it->second;
    held_.erase(it);
    Apply(next, out);
    ++next_seq_;
  }
  std::erase_if(held_, [&](const auto& h) { return h.first < next_seq_; });
}

void RobotAgent::Apply(const TeamMessage& msg, protocol::Outbox* out) {
  std::visit([&](const auto& m) { Apply(m, out); }, msg);
}

void RobotAgent::Apply(const protocol::RolloutAnnounce& msg, protocol::Outbox* out) {
  if (newest_announced_ && msg.rollout_id <= *newest_announced_) {
    ++stats_.dropped_malformed;  // rollout ids increase
    return;
  }
  Binding b;
  b.rollout_id = msg.rollout_id;
  b.purpose = msg.purpose;
  b.transform = &transform_;
  // the deciding robot evaluates phi + sigma * eps_m; every other robot keeps its phi
  if (msg.purpose == protocol::Purpose::kCandidate && msg.robot == config_.robot) {
    if (deciding_ && msg.candidate >= 0 && msg.candidate < candidates_) {
      nn::Transform& c = candidate_[static_cast<std::size_t>(msg.candidate)];
      c.mutable_params() = transform_.params();
      AddScaled(sigma_, noise_.col(msg.candidate), &c.mutable_params());
      b.transform = &c;
    } else {
      ++stats_.dropped_malformed;
    }
  }
  // an evaluation of a decision: its slot, for checking the decision
  if ((msg.purpose == protocol::Purpose::kBaseline ||
       msg.purpose == protocol::Purpose::kCandidate) &&
      candidates_ > 0) {
    const int seeds = config_.method.eval_seeds;
    if (!check_.open || check_.round != msg.round || check_.robot != msg.robot) {
      const auto slots = static_cast<std::size_t>((candidates_ + 1) * seeds);
      check_.open = true;
      check_.round = msg.round;
      check_.robot = msg.robot;
      check_.returns.assign(slots, 0.0);
      check_.have.assign(slots, false);
      check_.slot_of.clear();
    }
    if (msg.candidate >= protocol::kNone && msg.candidate < candidates_ &&
        msg.repeat < static_cast<std::uint32_t>(seeds)) {
      check_.slot_of.emplace_back(
          msg.rollout_id, static_cast<std::size_t>((msg.candidate + 1) * seeds) + msg.repeat);
    } else {
      ++stats_.dropped_malformed;
    }
  }
  if (msg.purpose == protocol::Purpose::kGradient && tuner_ != nullptr) {
    tuner_->Clear();
    gradient_rollout_ = msg.rollout_id;
  }
  if (bound_.size() == bound_.capacity()) {
    bound_.erase(bound_.begin());  // far more announced rollouts than can run
    ++stats_.dropped_stale;
  }
  bound_.push_back(b);
  newest_announced_ = msg.rollout_id;
  // an observation that came early
  if (deferred_) {
    const protocol::Observation obs = *deferred_;
    deferred_.reset();
    Receive(obs, /*retry=*/true, out);
  }
}

void RobotAgent::Apply(const protocol::RolloutReturn& msg, protocol::Outbox* /*out*/) {
  // an evaluation's return, for checking its decision
  if (check_.open && msg.kind == protocol::ReturnKind::kTotal) {
    for (const auto& [id, slot] : check_.slot_of) {
      if (id != msg.rollout_id) continue;
      check_.returns[slot] = msg.value;
      check_.have[slot] = true;
    }
  }
  // local fine-tuning: the CRN baseline (the nominal episode's prefix) and the gradient return
  if (tuner_ == nullptr) return;
  if (msg.purpose == protocol::Purpose::kNominal &&
      msg.kind == protocol::ReturnKind::kDiscountedPrefix) {
    crn_baseline_ = msg.value;
    return;
  }
  if (msg.purpose != protocol::Purpose::kGradient || gradient_rollout_ != msg.rollout_id) return;
  double baseline = msg.value;
  if (crn_baseline_) {
    baseline = *crn_baseline_;
  } else if (return_count_ > 0) {
    baseline = return_sum_ / static_cast<double>(return_count_);
  }
  KeepRunningTransform();
  stats_.gradient_updates +=
      static_cast<std::uint64_t>(tuner_->Update(&transform_, msg.value - baseline));
  return_sum_ += msg.value;
  ++return_count_;
  crn_baseline_.reset();
  gradient_rollout_.reset();
  tuner_->Clear();
}

void RobotAgent::Verify(const protocol::DecisionResult& msg) const {
  const std::string who = "robot " + std::to_string(config_.robot) + ": the decision of robot " +
                          std::to_string(msg.robot) + " in round " + std::to_string(msg.round);
  if (!check_.open || check_.round != msg.round || check_.robot != msg.robot ||
      std::find(check_.have.begin(), check_.have.end(), false) != check_.have.end()) {
    throw std::runtime_error(who +
                             " came without the returns of all its evaluations; stopping the run");
  }
  const protocol::DecisionOutcome o =
      protocol::Decide(check_.returns, candidates_, config_.method.eval_seeds,
                       config_.method.accept_margin, config_.method.always_accept);
  if (o.accepted != msg.accepted) {
    throw std::runtime_error(
        who + " says " +
        (msg.accepted == protocol::kNone ? std::string("reject")
                                         : "accept candidate " + std::to_string(msg.accepted)) +
        ", but the returns broadcast for it say " +
        (o.accepted == protocol::kNone ? std::string("reject")
                                       : "accept candidate " + std::to_string(o.accepted)) +
        " (R0 " + std::to_string(o.baseline_return) + ", best " + std::to_string(o.best_return) +
        "); stopping the run");
  }
}

void RobotAgent::Apply(const protocol::DecisionResult& msg, protocol::Outbox* /*out*/) {
  if (candidates_ > 0) {
    Verify(msg);
    check_.open = false;
  }
  if (msg.robot != config_.robot) return;
  if (!deciding_) {
    ++stats_.dropped_malformed;
    return;
  }
  deciding_ = false;
  if (msg.accepted >= 0 && msg.accepted < candidates_) {
    // phi_i += alpha * sigma * eps_m*
    KeepRunningTransform();
    AddScaled(step_, noise_.col(msg.accepted), &transform_.mutable_params());
    ++stats_.accepted_updates;
  } else if (msg.accepted != protocol::kNone) {
    ++stats_.dropped_malformed;
  }
}

void RobotAgent::Apply(const protocol::TeamEvent& msg, protocol::Outbox* /*out*/) {
  switch (msg.kind) {
    case protocol::EventKind::kRunStart:
      ResetRun();
      in_run_ = true;
      ended_ = false;
      return;
    case protocol::EventKind::kDecisionStart:
      if (msg.robot != config_.robot) return;
      if (msg.count != candidates_ || candidates_ < 1) {
        ++stats_.dropped_malformed;
        return;
      }
      // eps_1..eps_M ~ N(0, I) from this robot's own stream; only this robot knows them
      for (int m = 0; m < candidates_; ++m) DrawNoise(noise_.col(m));
      deciding_ = true;
      return;
    case protocol::EventKind::kPerturb:
      if (!uses_transform_) return;
      DrawNoise(scratch_noise_);
      KeepRunningTransform();
      AddScaled(sigma_, scratch_noise_, &transform_.mutable_params());
      ++stats_.perturbations;
      return;
    case protocol::EventKind::kCheckpoint:
      // the coordinator sends it where nothing runs and no decision or gradient step is open
      if (deciding_ || check_.open || gradient_rollout_ || crn_baseline_) {
        throw std::runtime_error("robot " + std::to_string(config_.robot) + ": checkpoint " +
                                 std::to_string(msg.round) +
                                 " came while a decision or gradient step was open; stopping "
                                 "the run");
      }
      ++stats_.checkpoints;
      checkpoint_ = RobotCheckpoint{msg.round, Snapshot(msg.round)};
      return;
    case protocol::EventKind::kRunEnd:
      in_run_ = false;
      ended_ = true;
      bound_.clear();
      newest_announced_.reset();
      deferred_.reset();
      held_.clear();
      return;
  }
  ++stats_.dropped_malformed;
}

// ---------------------------------------------------------------------------------------------

void RobotAgent::ResetRun() {
  // every per-run state back to its start: phi = 0, statistics, optimiser, streams
  transform_.mutable_params().setZero();
  for (nn::Transform& c : candidate_) c.mutable_params().setZero();
  normalizer_.Reset();
  if (tuner_ != nullptr) {
    tuner_->Clear();
    tuner_->ResetOptimizer();
  }
  const auto r = static_cast<std::uint64_t>(config_.robot);
  perturb_rng_ = core::Rng(config_.run_seed, core::Stream::kPerturb, r);
  action_rng_ = core::Rng(config_.run_seed, core::Stream::kAction, r);
  bound_.clear();
  newest_announced_.reset();
  next_step_ = 0;
  has_last_action_ = false;
  deciding_ = false;
  gradient_rollout_.reset();
  check_.open = false;
  crn_baseline_.reset();
  return_sum_ = 0.0;
  return_count_ = 0;
}

namespace {

// "DCADARS2": format 2, the transform without LayerNorm gain and bias (docs/METHODS.md
// §Transform); format 1 ("DCADARS1") held the older transform, whose phi had 64 more values
constexpr std::uint64_t kSnapshotMagic = 0x3253524144414344ULL;
constexpr std::uint64_t kSnapshotMagicV1 = 0x3153524144414344ULL;

void PutRng(core::ByteWriter& w, const core::Rng& rng) { w.Put(rng.state()); }
core::Rng GetRng(core::ByteReader& r) {
  core::Rng rng;
  rng.set_state(r.Get<core::Rng::State>());
  return rng;
}

}  // namespace

std::string RobotAgent::Snapshot(std::uint32_t index) const {
  core::ByteWriter w;
  w.Put(kSnapshotMagic);
  w.Put<std::int32_t>(config_.robot);
  w.Put<std::uint64_t>(config_.run_seed);
  w.Put<std::uint8_t>(static_cast<std::uint8_t>(config_.method.kind));
  w.Put<std::int64_t>(transform_.num_params());
  w.Put<std::uint32_t>(index);
  // the team position: the marker is applied, the next message is next_seq_
  w.Put<std::uint32_t>(next_seq_ + 1);
  w.Put<std::uint8_t>(newest_announced_ ? 1 : 0);
  w.Put<std::uint32_t>(newest_announced_.value_or(0));
  const Eigen::VectorXf& phi = transform_.params();
  w.PutArray(phi.data(), static_cast<std::size_t>(phi.size()));
  w.Put<std::int64_t>(normalizer_.count());
  w.PutVector(normalizer_.mean());
  w.PutVector(normalizer_.m2());
  w.Put<std::uint8_t>(tuner_ != nullptr ? 1 : 0);
  if (tuner_ != nullptr) {
    const nn::Adam& adam = tuner_->adam();
    w.Put<std::int64_t>(adam.step_count());
    w.PutArray(adam.first_moment().data(), static_cast<std::size_t>(adam.first_moment().size()));
    w.PutArray(adam.second_moment().data(), static_cast<std::size_t>(adam.second_moment().size()));
  }
  PutRng(w, perturb_rng_);
  PutRng(w, action_rng_);
  w.Put<double>(return_sum_);
  w.Put<std::int64_t>(return_count_);
  w.Put(stats_);
  return w.Finish();
}

std::optional<RobotCheckpoint> RobotAgent::TakeCheckpoint() {
  std::optional<RobotCheckpoint> c = std::move(checkpoint_);
  checkpoint_.reset();
  return c;
}

void RobotAgent::Restore(std::string_view state, const std::string& what) {
  core::ByteReader r(state, what);
  const auto magic = r.Get<std::uint64_t>();
  if (magic == kSnapshotMagicV1) {
    r.Fail(
        "a robot checkpoint of an older build (format 1: its transform has a LayerNorm gain and "
        "bias, this build's has none); it cannot be resumed: run the experiment again "
        "(--overwrite)");
  }
  if (magic != kSnapshotMagic) r.Fail("not a robot checkpoint");
  const auto robot = r.Get<std::int32_t>();
  const auto seed = r.Get<std::uint64_t>();
  const auto kind = r.Get<std::uint8_t>();
  const auto params = r.Get<std::int64_t>();
  if (robot != config_.robot) r.Fail("a checkpoint of robot " + std::to_string(robot));
  if (seed != config_.run_seed) r.Fail("a checkpoint of a run with seed " + std::to_string(seed));
  if (kind != static_cast<std::uint8_t>(config_.method.kind)) {
    r.Fail("a checkpoint of another method");
  }
  if (params != transform_.num_params()) {
    r.Fail("a transform of " + std::to_string(params) + " parameters, this one has " +
           std::to_string(transform_.num_params()));
  }
  ResetRun();
  r.Get<std::uint32_t>();  // the checkpoint's index
  next_seq_ = r.Get<std::uint32_t>();
  const bool announced = r.Get<std::uint8_t>() != 0;
  const auto newest = r.Get<std::uint32_t>();
  if (announced) newest_announced_ = newest;
  r.GetArray(transform_.mutable_params().data(), static_cast<std::size_t>(params));
  const auto count = r.Get<std::int64_t>();
  const auto dim = static_cast<std::size_t>(normalizer_.dim());
  const std::vector<double> mean = r.GetVector<double>(dim);
  const std::vector<double> m2 = r.GetVector<double>(dim);
  try {
    normalizer_.SetState(count, mean, m2);
  } catch (const std::invalid_argument& e) {
    r.Fail(e.what());
  }
  const bool tuned = r.Get<std::uint8_t>() != 0;
  if (tuned != (tuner_ != nullptr)) r.Fail("a checkpoint of another method");
  if (tuner_ != nullptr) {
    const auto step = r.Get<std::int64_t>();
    Eigen::VectorXf m(params), v(params);
    r.GetArray(m.data(), static_cast<std::size_t>(params));
    r.GetArray(v.data(), static_cast<std::size_t>(params));
    try {
      tuner_->SetOptimizerState(step, m, v);
    } catch (const std::invalid_argument& e) {
      r.Fail(e.what());
    }
  }
  perturb_rng_ = GetRng(r);
  action_rng_ = GetRng(r);
  return_sum_ = r.Get<double>();
  return_count_ = r.Get<std::int64_t>();
  stats_ = r.Get<RobotStats>();
  r.ExpectEnd();
  in_run_ = true;
  ended_ = false;
  held_.clear();
  deferred_.reset();
  checkpoint_.reset();
}

void RobotAgent::KeepRunningTransform() {
  // rollouts announced with the current phi keep running with it: they move to a copy
  const bool used = std::any_of(bound_.begin(), bound_.end(),
                                [&](const Binding& b) { return b.transform == &transform_; });
  if (!used) return;
  nn::Transform* copy = nullptr;
  for (const std::unique_ptr<nn::Transform>& t : kept_) {
    const bool in_use = std::any_of(bound_.begin(), bound_.end(),
                                    [&](const Binding& b) { return b.transform == t.get(); });
    if (!in_use) {
      copy = t.get();
      break;
    }
  }
  if (copy == nullptr) {
    kept_.push_back(std::make_unique<nn::Transform>(transform_.obs_dim()));
    copy = kept_.back().get();
  }
  copy->mutable_params() = transform_.params();
  for (Binding& b : bound_) {
    if (b.transform == &transform_) b.transform = copy;
  }
}

void RobotAgent::DrawNoise(Eigen::Ref<Eigen::VectorXf> noise) {
  for (Eigen::Index k = 0; k < noise.size(); ++k) {
    noise[k] = static_cast<float>(perturb_rng_.Normal());
  }
}

void RobotAgent::AddScaled(float scale, const Eigen::Ref<const Eigen::VectorXf>& noise,
                           Eigen::VectorXf* phi) {
  // the increment is rounded to float first, so phi + delta is exactly what is stored
  delta_ = scale * noise;
  *phi += delta_;
}

}  // namespace dcada::robot
