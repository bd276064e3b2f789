#include "common/train/a2c_trainer.h"

#include <algorithm>
#include <cmath>
#include <deque>

#include "common/core/rng.h"
#include "common/nn/tanh_gaussian.h"
#include "common/train/chunk_pool.h"
#include "common/train/gae.h"

namespace dcada::train {
namespace {

constexpr int kRobots = sim::kNumRobots;
constexpr std::uint64_t kTrainTag = 0x545241494eULL;  // "TRAIN": training episode seeds
constexpr std::size_t kWindow = 50;                   // episodes in the recent-return window

// [begin, end) of chunk c when n items are split into `chunks` nearly equal parts
std::pair<int, int> ChunkRange(int n, int chunks, int c) {
  const int base = n / chunks;
  const int extra = n % chunks;
  const int begin = c * base + std::min(c, extra);
  return {begin, begin + base + (c < extra ? 1 : 0)};
}

// entropy of the squashed policy estimated from the sample, -log pi(tanh(u)), with its
// reparameterised gradient (u = mean + sigma * n): unlike the pre-tanh Gaussian's entropy it
// does not reward a huge sigma that saturates tanh (which would turn the policy bang-bang)
struct EntropyTerm {
  double value = 0.0;
  Eigen::Vector2f d_mean;
  Eigen::Vector2f d_log_std;
};
EntropyTerm SquashedEntropy(const Eigen::Vector2f& u, const Eigen::Vector2f& mean,
                            const Eigen::Vector2f& log_std) {
  EntropyTerm h;
  h.value = -nn::LogProb(u, mean, log_std);
  for (int j = 0; j < sim::kActionDim; ++j) {
    const double sigma = std::exp(static_cast<double>(log_std(j)));
    const double n = (static_cast<double>(u(j)) - mean(j)) / sigma;
    const double t = std::tanh(static_cast<double>(u(j)));
    // d/du log(1 - tanh^2 u) = -2 tanh u; du/dmean = 1, du/dlog_std = sigma n
    h.d_mean(j) = static_cast<float>(-2.0 * t);
    h.d_log_std(j) = static_cast<float>(1.0 - 2.0 * t * sigma * n);
  }
  return h;
}

}  // namespace

struct A2cTrainer::Impl {
  const sim::World& world;
  A2cConfig cfg;
  std::uint64_t seed;
  ChunkPool pool;
  nn::Adam policy_opt;
  nn::Adam value_opt;
  std::vector<sim::WorldState> envs;
  std::vector<std::uint64_t> episode_index;  // per env: episodes started
  std::vector<core::Rng> action_rng;         // per env
  std::vector<double> discounted;            // per env: running discounted return
  RunningMeanVar return_scale;
  std::deque<double> recent_return, recent_success, recent_progress;
  UpdateStats stats;

  Impl(const sim::World& w, const A2cConfig& c, std::uint64_t s, int policy_params,
       int value_params)
      : world(w),
        cfg(c),
        seed(s),
        pool(c.threads),
        policy_opt(policy_params, c.learning_rate),
        value_opt(value_params, c.value_learning_rate) {
    const auto n = static_cast<std::size_t>(c.num_envs);
    envs.resize(n);
    episode_index.assign(n, 0);
    discounted.assign(n, 0.0);
    for (std::size_t e = 0; e < n; ++e) {
      action_rng.emplace_back(seed, core::Stream::kAction, e);
      ResetEnv(e);
    }
  }

  void ResetEnv(std::size_t e) {
    world.Reset(core::DeriveSeed(seed, kTrainTag, e, episode_index[e]++), &envs[e]);
  }

  // writes robot observations of every env as columns e * 4 + i of x (d x 4E)
  void Gather(Eigen::MatrixXf* x) const {
    const int d = world.obs_dim();
    for (std::size_t e = 0; e < envs.size(); ++e) {
      for (int i = 0; i < kRobots; ++i) {
        const auto col = static_cast<Eigen::Index>(e * kRobots + static_cast<std::size_t>(i));
        x->col(col) = Eigen::Map<const Eigen::VectorXf>(world.Observation(envs[e], i), d);
      }
    }
  }

  void RecordEpisode(const sim::WorldState& s) {
    auto push = [](std::deque<double>* q, double v) {
      q->push_back(v);
      if (q->size() > kWindow) q->pop_front();
    };
    push(&recent_return, s.episode_return);
    push(&recent_success, s.success ? 1.0 : 0.0);
    push(&recent_progress, world.Progress(s));
    ++stats.episodes;
  }
};

A2cTrainer::A2cTrainer(const sim::World& world, const A2cConfig& config, std::uint64_t seed)
    : policy_({world.obs_dim(), 256, 256, 2 * sim::kActionDim}),
      value_({world.obs_dim(), config.value_hidden, config.value_hidden, 1}) {
  core::Rng init(seed, core::Stream::kPolicyInit);
  policy_.InitGlorot(init, 0.01F);
  value_.InitGlorot(init, 1.0F);
  impl_ = std::make_unique<Impl>(world, config, seed, policy_.num_params(), value_.num_params());
}

A2cTrainer::~A2cTrainer() = default;

nn::Policy A2cTrainer::policy() const {
  nn::PolicyArch arch;
  arch.obs_dim = impl_->world.obs_dim();
  return policy_.ToPolicy(arch);
}

std::vector<nn::NamedTensor> A2cTrainer::value_tensors() const {
  // value.l<k>.w [out x in] row-major and value.l<k>.b [out], as the policy's tensors
  std::vector<nn::NamedTensor> out;
  const auto& sizes = value_.sizes();
  for (int k = 0; k < value_.num_layers(); ++k) {
    const int in = sizes[static_cast<std::size_t>(k)];
    const int rows = sizes[static_cast<std::size_t>(k) + 1];
    nn::NamedTensor w{"value.l" + std::to_string(k + 1) + ".w", {rows, in}, {}};
    for (int r = 0; r < rows; ++r) {
      for (int c = 0; c < in; ++c) {
        w.data.push_back(value_.params()(value_.weight_offset(k) + c * rows + r));
      }
    }
    nn::NamedTensor b{"value.l" + std::to_string(k + 1) + ".b", {rows}, {}};
    for (int r = 0; r < rows; ++r) b.data.push_back(value_.params()(value_.bias_offset(k) + r));
    out.push_back(std::move(w));
    out.push_back(std::move(b));
  }
  return out;
}

void A2cTrainer::Train(std::int64_t total_steps,
                       const std::function<void(const UpdateStats&)>& on_update) {
  Impl& m = *impl_;
  const A2cConfig& cfg = m.cfg;
  const int d = m.world.obs_dim();
  const int num_envs = cfg.num_envs;
  const int n = cfg.n_steps;
  const int cols_per_step = num_envs * kRobots;
  const int batch = cols_per_step * n;
  const nn::PolicyArch arch = [&] {
    nn::PolicyArch a;
    a.obs_dim = d;
    return a;
  }();

  Eigen::MatrixXf x_all(d, batch);                // observations of the whole segment
  Eigen::MatrixXf u_all(sim::kActionDim, batch);  // pre-tanh actions taken
  std::vector<Segment> segments(static_cast<std::size_t>(num_envs));
  std::vector<nn::MlpCache> caches(static_cast<std::size_t>(cfg.chunks));
  std::vector<nn::MlpCache> vcaches(static_cast<std::size_t>(cfg.chunks));
  Eigen::MatrixXf x_step(d, cols_per_step), y_step(2 * sim::kActionDim, cols_per_step),
      v_step(1, cols_per_step);

  while (m.stats.env_steps < total_steps) {
    // collect n steps of every env with actions sampled from the current policy
    for (auto& seg : segments) {
      seg.rewards.assign(static_cast<std::size_t>(n), 0.0);
      seg.values.assign(static_cast<std::size_t>(n), 0.0);
      seg.dones.assign(static_cast<std::size_t>(n), false);
      seg.terminal_values.assign(static_cast<std::size_t>(n), 0.0);
    }
    for (int t = 0; t < n; ++t) {
      m.Gather(&x_step);
      nn::MlpCache pc, vc;
      policy_.Forward(x_step, &pc, &y_step);
      value_.Forward(x_step, &vc, &v_step);
      x_all.middleCols(static_cast<Eigen::Index>(t) * cols_per_step, cols_per_step) = x_step;
      std::vector<sim::JointAction> actions(static_cast<std::size_t>(num_envs));
      for (int e = 0; e < num_envs; ++e) {
        double v = 0.0;
        for (int i = 0; i < kRobots; ++i) {
          const int col = e * kRobots + i;
          const nn::TanhSample s = nn::Sample(
              y_step.col(col).head<2>(),
              nn::ClampLogStd(y_step.col(col).tail<2>(), arch.log_std_min, arch.log_std_max),
              m.action_rng[static_cast<std::size_t>(e)]);
          // element-wise: GCC 12 warns falsely on a vectorised 2-float column copy
          const Eigen::Index ucol = static_cast<Eigen::Index>(t) * cols_per_step + col;
          u_all(0, ucol) = s.u(0);
          u_all(1, ucol) = s.u(1);
          actions[static_cast<std::size_t>(e)][static_cast<std::size_t>(i)] = {s.action(0),
                                                                               s.action(1)};
          v += v_step(0, col) / kRobots;
        }
        segments[static_cast<std::size_t>(e)].values[static_cast<std::size_t>(t)] = v;
      }
      // step every env (disjoint states: chunks run in parallel)
      std::vector<sim::StepResult> results(static_cast<std::size_t>(num_envs));
      m.pool.Run(cfg.chunks, [&](int c) {
        const auto [b, end] = ChunkRange(num_envs, cfg.chunks, c);
        for (int e = b; e < end; ++e) {
          const auto eu = static_cast<std::size_t>(e);
          results[eu] = m.world.Step(actions[eu], &m.envs[eu]);
        }
      });
      // rewards scaled by the running scale of the discounted return; finished envs restart
      for (int e = 0; e < num_envs; ++e) {
        const auto eu = static_cast<std::size_t>(e);
        const sim::StepResult& r = results[eu];
        m.discounted[eu] = m.discounted[eu] * cfg.gamma + r.reward;
        m.return_scale.Add(m.discounted[eu]);
        auto& seg = segments[eu];
        seg.rewards[static_cast<std::size_t>(t)] = r.reward / (m.return_scale.stddev() + 1e-8);
        seg.dones[static_cast<std::size_t>(t)] = r.done;
        if (r.done && r.success && cfg.bootstrap_success) {
          seg.terminal_values[static_cast<std::size_t>(t)] =
              seg.values[static_cast<std::size_t>(t)];
        }
        if (r.done) {
          m.RecordEpisode(m.envs[eu]);
          m.discounted[eu] = 0.0;
          m.ResetEnv(eu);
        }
      }
      m.stats.env_steps += num_envs;
    }
    // bootstrap from the value of the observation after the segment
    m.Gather(&x_step);
    {
      nn::MlpCache vc;
      value_.Forward(x_step, &vc, &v_step);
    }
    std::vector<double> adv(static_cast<std::size_t>(num_envs * n));
    std::vector<double> ret(adv.size());
    for (int e = 0; e < num_envs; ++e) {
      auto& seg = segments[static_cast<std::size_t>(e)];
      double v = 0.0;
      for (int i = 0; i < kRobots; ++i) v += v_step(0, e * kRobots + i) / kRobots;
      seg.bootstrap_value = v;
      std::vector<double> a, g;
      ComputeGae(seg, cfg.gamma, cfg.gae_lambda, &a, &g);
      for (int t = 0; t < n; ++t) {
        adv[static_cast<std::size_t>(t * num_envs + e)] = a[static_cast<std::size_t>(t)];
        ret[static_cast<std::size_t>(t * num_envs + e)] = g[static_cast<std::size_t>(t)];
      }
    }
    // normalise advantages over the batch
    RunningMeanVar adv_stats;
    for (double a : adv) adv_stats.Add(a);
    for (double& a : adv) a = (a - adv_stats.mean()) / (adv_stats.stddev() + 1e-8);

    // gradients: chunks of whole (step, env) groups of 4 robots, summed in chunk order
    const int groups = num_envs * n;
    std::vector<Eigen::VectorXf> pgrads(static_cast<std::size_t>(cfg.chunks)),
        vgrads(static_cast<std::size_t>(cfg.chunks));
    std::vector<double> ploss(static_cast<std::size_t>(cfg.chunks)), vloss(ploss.size()),
        ent(ploss.size());
    m.pool.Run(cfg.chunks, [&](int c) {
      const auto cu = static_cast<std::size_t>(c);
      const auto [g0, g1] = ChunkRange(groups, cfg.chunks, c);
      const int c0 = g0 * kRobots;
      const int cols = (g1 - g0) * kRobots;
      const Eigen::MatrixXf x = x_all.middleCols(c0, cols);
      Eigen::MatrixXf y, v;
      policy_.Forward(x, &caches[cu], &y);
      value_.Forward(x, &vcaches[cu], &v);
      Eigen::MatrixXf dy = Eigen::MatrixXf::Zero(y.rows(), cols);
      Eigen::MatrixXf dv = Eigen::MatrixXf::Zero(1, cols);
      const double inv_groups = 1.0 / groups;
      for (int g = g0; g < g1; ++g) {
        const double a = adv[static_cast<std::size_t>(g)];
        double vteam = 0.0;
        for (int i = 0; i < kRobots; ++i) vteam += v(0, (g - g0) * kRobots + i) / kRobots;
        const double err = vteam - ret[static_cast<std::size_t>(g)];
        vloss[cu] += 0.5 * err * err * inv_groups;
        for (int i = 0; i < kRobots; ++i) {
          const int col = (g - g0) * kRobots + i;
          const Eigen::Vector2f u = u_all.col(c0 + col);
          const Eigen::Vector2f mean = y.col(col).head<2>();
          const Eigen::Vector2f raw_log_std = y.col(col).tail<2>();
          const Eigen::Vector2f log_std =
              nn::ClampLogStd(raw_log_std, arch.log_std_min, arch.log_std_max);
          const nn::LogProbGrad lp = nn::LogProbGradient(u, mean, log_std);
          // policy loss -A * mean_i log pi_i minus the entropy bonus, averaged over groups
          const double w = inv_groups / kRobots;
          ploss[cu] += -a * nn::LogProb(u, mean, log_std) * w;
          const EntropyTerm h = SquashedEntropy(u, mean, log_std);
          ent[cu] += h.value * w;
          Eigen::Vector2f d_log_std;
          for (int j = 0; j < sim::kActionDim; ++j) {
            dy(j, col) =
                static_cast<float>((-a * lp.d_mean(j) - cfg.entropy_coef * h.d_mean(j)) * w);
            d_log_std(j) =
                static_cast<float>((-a * lp.d_log_std(j) - cfg.entropy_coef * h.d_log_std(j)) * w);
          }
          nn::MaskClampedGrad(raw_log_std, arch.log_std_min, arch.log_std_max, &d_log_std);
          dy.block<2, 1>(2, col) = d_log_std;
          dv(0, col) = static_cast<float>(cfg.value_coef * err * inv_groups / kRobots);
        }
      }
      vloss[cu] *= cfg.value_coef;
      pgrads[cu] = Eigen::VectorXf::Zero(policy_.num_params());
      vgrads[cu] = Eigen::VectorXf::Zero(value_.num_params());
      policy_.Backward(caches[cu], dy, &pgrads[cu], nullptr);
      value_.Backward(vcaches[cu], dv, &vgrads[cu], nullptr);
    });
    Eigen::VectorXf pgrad = pgrads[0];
    Eigen::VectorXf vgrad = vgrads[0];
    double pl = ploss[0], vl = vloss[0], en = ent[0];
    for (std::size_t c = 1; c < pgrads.size(); ++c) {
      pgrad += pgrads[c];
      vgrad += vgrads[c];
      pl += ploss[c];
      vl += vloss[c];
      en += ent[c];
    }
    m.stats.grad_norm = nn::ClipGradNorm(&pgrad, cfg.max_grad_norm);
    nn::ClipGradNorm(&vgrad, cfg.max_grad_norm);
    m.policy_opt.Step(&policy_.mutable_params(), pgrad);
    m.value_opt.Step(&value_.mutable_params(), vgrad);

    ++m.stats.update;
    m.stats.policy_loss = pl;
    m.stats.value_loss = vl;
    m.stats.entropy = en;
    auto mean = [](const std::deque<double>& q) {
      double s = 0.0;
      for (double v : q) s += v;
      return q.empty() ? 0.0 : s / static_cast<double>(q.size());
    };
    m.stats.recent_return = mean(m.recent_return);
    m.stats.recent_success = mean(m.recent_success);
    m.stats.recent_progress = mean(m.recent_progress);
    if (on_update) on_update(m.stats);
  }
}

}  // namespace dcada::train
