#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdlib>
#include <optional>
#include <ostream>
#include <sstream>

#include "common/cli/commands.h"
#include "common/config/checkpoint.h"
#include "common/config/tables.h"
#include "common/core/atomic_file.h"
#include "common/eval/controller.h"
#include "common/eval/summary.h"
#include "common/train/a2c_trainer.h"

namespace dcada::cli {
namespace {

std::string Duration(double seconds) {
  const auto s = static_cast<long>(seconds);
  std::ostringstream o;
  if (s >= 3600) o << s / 3600 << "h";
  if (s >= 60) o << (s % 3600) / 60 << "m";
  o << s % 60 << "s";
  return o.str();
}

std::string CurveHeader() {
  return "update,env_steps,episodes,wall_seconds,recent_return,recent_success,recent_progress,"
         "policy_loss,value_loss,entropy,grad_norm\n";
}

std::string CurveRow(const train::UpdateStats& s, double wall) {
  std::ostringstream o;
  o.precision(10);
  o << s.update << ',' << s.env_steps << ',' << s.episodes << ',' << wall << ',' << s.recent_return
    << ',' << s.recent_success << ',' << s.recent_progress << ',' << s.policy_loss << ','
    << s.value_loss << ',' << s.entropy << ',' << s.grad_norm << '\n';
  return o.str();
}

std::filesystem::path WithSuffix(const std::filesystem::path& p, const std::string& suffix) {
  std::filesystem::path out = p;
  out.replace_extension();
  out += suffix;
  return out;
}

}  // namespace

int RunPretrain(const PretrainOptions& opts, std::ostream& out) {
  sim::EnvKind env = sim::EnvKind::kMapping;
  if (!sim::ParseEnvName(opts.env, &env)) {
    throw std::invalid_argument("--env: unknown value '" + opts.env +
                                "'; allowed: warehouse, search_rescue, mapping");
  }
  const sim::World world(config::LoadEnvParams(env), config::LoadLevel(opts.level),
                         config::LoadStress("clean"));
  train::A2cConfig cfg;
  cfg.num_envs = opts.num_envs;
  cfg.n_steps = opts.n_steps;
  cfg.learning_rate = opts.learning_rate;
  cfg.entropy_coef = opts.entropy_coef;
  cfg.threads = opts.threads;
  train::A2cTrainer trainer(world, cfg, opts.seed);

  const std::filesystem::path curve_path =
      opts.curve.empty() ? WithSuffix(opts.out, ".curve.csv") : std::filesystem::path(opts.curve);
  std::string curve = CurveHeader();
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  double last_report = 0.0;
  // model selection: every eval_every steps the deterministic policy plays validation episodes
  // (seed validation_seed, disjoint from the final evaluation's); the best by mean progress
  // (then reward) is the one saved
  std::optional<nn::Policy> best;
  eval::EpisodeSummary best_val;
  std::int64_t best_steps = 0;
  std::int64_t next_eval = opts.eval_every;
  std::int64_t last_steps = 0;
  std::int64_t validated_at = -1;
  auto validate = [&](std::int64_t steps) {
    if (steps == validated_at) return;
    validated_at = steps;
    const nn::Policy candidate = trainer.policy();
    eval::PolicyController ctl(candidate);
    const eval::EpisodeSummary v = eval::Summarize(
        eval::RunEpisodes(world, ctl, opts.validation_seed, opts.validation_episodes));
    const bool better =
        !best || v.progress.mean > best_val.progress.mean ||
        (v.progress.mean == best_val.progress.mean && v.reward.mean > best_val.reward.mean);
    spdlog::info(
        "pretrain: validation at {} steps: reward {:.1f}, success {:.2f}, progress "
        "{:.3f}{}",
        steps, v.reward.mean, v.success_rate, v.progress.mean, better ? " (best)" : "");
    if (better) {
      best = candidate;
      best_val = v;
      best_steps = steps;
    }
  };
  spdlog::info("pretrain: {} under {}, {} joint steps, seed {}, {} envs x {} steps per update",
               sim::EnvName(env), opts.level, opts.steps, opts.seed, cfg.num_envs, cfg.n_steps);
  trainer.Train(opts.steps, [&](const train::UpdateStats& s) {
    const double wall = elapsed();
    curve += CurveRow(s, wall);
    last_steps = s.env_steps;
    if (opts.eval_every > 0 && s.env_steps >= next_eval) {
      next_eval += opts.eval_every;
      validate(s.env_steps);
    }
    if (wall - last_report >= opts.progress_seconds || s.env_steps >= opts.steps) {
      last_report = wall;
      const double rate = static_cast<double>(s.env_steps) / wall;
      const double eta = rate > 0 ? static_cast<double>(opts.steps - s.env_steps) / rate : 0.0;
      spdlog::info(
          "pretrain: {:>10}/{} steps ({:5.1f}%), {:.0f} steps/s, ETA {}, episodes {}, "
          "return {:.1f}, success {:.2f}, progress {:.3f}",
          s.env_steps, opts.steps,
          100.0 * static_cast<double>(s.env_steps) / static_cast<double>(opts.steps), rate,
          Duration(eta), s.episodes, s.recent_return, s.recent_success, s.recent_progress);
      core::WriteFileAtomic(curve_path, curve);
    }
  });
  core::WriteFileAtomic(curve_path, curve);
  const double train_seconds = elapsed();

  validate(last_steps);
  // final H0 metrics of the selected deterministic policy on seeds the training never used
  const nn::Policy policy = *best;
  eval::PolicyController controller(policy);
  const eval::EpisodeSummary sum =
      eval::Summarize(eval::RunEpisodes(world, controller, opts.eval_seed, opts.eval_episodes));
  config::CheckpointMeta meta =
      config::MakeMeta(env, opts.command_line, opts.seed, static_cast<std::uint64_t>(opts.steps));
  meta.metrics = {{"train_seconds", train_seconds},
                  {"selected_at_steps", static_cast<double>(best_steps)},
                  {"validation_seed", static_cast<double>(opts.validation_seed)},
                  {"validation_episodes", opts.validation_episodes},
                  {"validation_mean_progress", best_val.progress.mean},
                  {"validation_mean_reward", best_val.reward.mean},
                  {"eval_episodes", sum.episodes},
                  {"eval_seed", static_cast<double>(opts.eval_seed)},
                  {"eval_mean_reward", sum.reward.mean},
                  {"eval_std_reward", sum.reward.std},
                  {"eval_success_rate", sum.success_rate},
                  {"eval_mean_progress", sum.progress.mean}};
  meta.notes = "A2C under " + opts.level + ": " + std::to_string(cfg.num_envs) + " envs x " +
               std::to_string(cfg.n_steps) + " steps, lr " + std::to_string(cfg.learning_rate) +
               ", entropy " + std::to_string(cfg.entropy_coef) + ", gamma " +
               std::to_string(cfg.gamma) + ", gae lambda " + std::to_string(cfg.gae_lambda);
  config::SaveCheckpoint(opts.out, policy, meta, trainer.value_tensors());

  // the curve as a picture, when python3 with matplotlib is there
  const std::filesystem::path png = WithSuffix(curve_path, ".png");
  // Debian's interpreter has python3-matplotlib; another python3 on PATH may not
  std::string plot =
      std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3 '" : "python3 '";
  plot.append(DCADA_SOURCE_DIR).append("/deploy/plots/training_curve.py' '");
  plot.append(curve_path.string())
      .append("' '")
      .append(png.string())
      .append("' 'A2C pretraining: ");
  plot.append(std::string(sim::EnvName(env))).append(" ").append(opts.level).append("'");
  if (std::system(plot.c_str()) != 0) spdlog::info("no plot written (python3-matplotlib missing?)");

  out << "{\"checkpoint\":\"" << opts.out << "\",\"curve\":\"" << curve_path.string()
      << "\",\"train_seconds\":" << train_seconds << ",\"eval_episodes\":" << sum.episodes
      << ",\"eval_mean_reward\":" << sum.reward.mean
      << ",\"eval_success_rate\":" << sum.success_rate
      << ",\"eval_mean_progress\":" << sum.progress.mean << "}\n";
  return 0;
}

}  // namespace dcada::cli
