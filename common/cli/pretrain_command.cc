// `dcada pretrain`: A2C under H0, a checkpoint with provenance and a training curve
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <memory>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>

#include "common/cli/flag_checks.h"
#include "common/cli/plot_script.h"
#include "common/cli/subcommand.h"
#include "common/config/checkpoint.h"
#include "common/config/tables.h"
#include "common/core/atomic_file.h"
#include "common/eval/controller.h"
#include "common/eval/summary.h"
#include "common/train/a2c_trainer.h"
#include "common/train/model_selection.h"

namespace dcada::cli {
namespace {

struct PretrainOptions {
  std::string env;
  std::string world = "default";
  std::string level = "H0";
  std::int64_t steps = 20'000'000;
  std::uint64_t seed = 0;
  std::string out;
  std::string curve;  // default: <out>.curve.csv
  int num_envs = 16;
  int n_steps = 32;
  float learning_rate = 3e-4F;
  double entropy_coef = 0.01;
  int threads = 2;
  int eval_episodes = 100;
  std::uint64_t eval_seed = 1000;
  std::int64_t eval_every = 500'000;  // steps between validations (model selection)
  int validation_episodes = 16;
  std::uint64_t validation_seed = 2000;
  double progress_seconds = 10.0;
  std::string command_line;  // recorded in the checkpoint's provenance
};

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

// A2C under H0, a checkpoint with provenance and a training curve
int RunPretrain(const PretrainOptions& opts, std::ostream& out) {
  sim::EnvKind env = sim::EnvKind::kMapping;
  if (!sim::ParseEnvName(opts.env, &env)) {
    throw std::invalid_argument("--env: unknown value '" + opts.env +
                                "'; allowed: warehouse, search_rescue, mapping");
  }
  const sim::World world(config::LoadEnvParams(env, opts.world), config::LoadLevel(opts.level),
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
  double train_seconds = 0.0;
  // model selection (common/train): the best validated deterministic policy is the one saved
  train::SelectionConfig selection;
  selection.steps = opts.steps;
  selection.eval_every = opts.eval_every;
  selection.validation_episodes = opts.validation_episodes;
  selection.validation_seed = opts.validation_seed;
  const auto on_validation = [](std::int64_t steps, const eval::EpisodeSummary& v, bool is_best) {
    spdlog::info(
        "pretrain: validation at {} steps: reward {:.1f}, success {:.2f}, progress "
        "{:.3f}{}",
        steps, v.reward.mean, v.success_rate, v.progress.mean, is_best ? " (best)" : "");
  };
  spdlog::info(
      "pretrain: {} (world {}) under {}, {} joint steps, seed {}, {} envs x {} steps per update",
      sim::EnvName(env), opts.world, opts.level, opts.steps, opts.seed, cfg.num_envs, cfg.n_steps);
  const auto on_update = [&](const train::UpdateStats& s) {
    const double wall = elapsed();
    train_seconds = wall;
    curve += CurveRow(s, wall);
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
  };
  const train::SelectedPolicy best =
      train::TrainWithModelSelection(&trainer, world, selection, on_update, on_validation);
  core::WriteFileAtomic(curve_path, curve);

  // final H0 metrics of the selected deterministic policy on seeds the training never used
  const nn::Policy& policy = best.policy;
  eval::PolicyController controller(policy);
  const eval::EpisodeSummary sum =
      eval::Summarize(eval::RunEpisodes(world, controller, opts.eval_seed, opts.eval_episodes));
  config::CheckpointMeta meta = config::MakeMeta(
      env, opts.command_line, opts.seed, static_cast<std::uint64_t>(opts.steps), opts.world);
  meta.metrics = {{"train_seconds", train_seconds},
                  {"selected_at_steps", static_cast<double>(best.steps)},
                  {"validation_seed", static_cast<double>(opts.validation_seed)},
                  {"validation_episodes", opts.validation_episodes},
                  {"validation_mean_progress", best.validation.progress.mean},
                  {"validation_mean_reward", best.validation.reward.mean},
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
  RunPlotScript(
      "pretrain", "training_curve.py",
      {curve_path.string(), png.string(),
       "A2C pretraining: " + std::string(sim::EnvName(env)) +
           (opts.world == "default" ? "" : " (" + opts.world + " world)") + " " + opts.level},
      "");

  nlohmann::ordered_json line;
  line["checkpoint"] = opts.out;
  line["curve"] = curve_path.string();
  line["train_seconds"] = train_seconds;
  line["eval_episodes"] = sum.episodes;
  line["eval_mean_reward"] = sum.reward.mean;
  line["eval_success_rate"] = sum.success_rate;
  line["eval_mean_progress"] = sum.progress.mean;
  out << line.dump() << "\n";
  return 0;
}

}  // namespace

Subcommand RegisterPretrain(CLI::App& app) {
  auto opts = std::make_shared<PretrainOptions>();
  CLI::App* cmd = app.add_subcommand(
      "pretrain", "A2C pretraining of the shared policy under H0; writes a checkpoint");
  cmd->add_option("--env", opts->env, "warehouse, search_rescue or mapping")->required();
  cmd->add_option("--world", opts->world,
                  "world preset: default or paper (docs/SIMULATOR.md §World presets); recorded "
                  "in the checkpoint")
      ->capture_default_str();
  cmd->add_option("--out", opts->out, "checkpoint file to write")->required();
  cmd->add_option("--steps", opts->steps, "joint environment steps")
      ->check(WholeNumberOf<std::int64_t>(1))
      ->capture_default_str();
  cmd->add_option("--seed", opts->seed, "training seed")
      ->check(WholeNumberOf<std::uint64_t>())
      ->capture_default_str();
  cmd->add_option("--level", opts->level, "sensor level to train under")->capture_default_str();
  cmd->add_option("--curve", opts->curve, "training-curve CSV (default: <out>.curve.csv)");
  cmd->add_option("--envs", opts->num_envs, "parallel episodes")
      ->check(WholeNumberIn(1, 1024))
      ->capture_default_str();
  cmd->add_option("--n-steps", opts->n_steps, "steps per env between updates")
      ->check(WholeNumberIn(1, 10000))
      ->capture_default_str();
  cmd->add_option("--lr", opts->learning_rate, "policy learning rate (Adam)")
      ->check(Positive())
      ->capture_default_str();
  cmd->add_option("--entropy-coef", opts->entropy_coef, "entropy regularisation")
      ->check(NonNegative())
      ->capture_default_str();
  cmd->add_option("--threads", opts->threads, "worker threads (results do not depend on it)")
      ->check(WholeNumberIn(1, 64))
      ->capture_default_str();
  cmd->add_option("--eval-episodes", opts->eval_episodes, "episodes of the final evaluation")
      ->check(WholeNumberOf<int>(1))
      ->capture_default_str();
  cmd->add_option("--eval-seed", opts->eval_seed, "run seed of the final evaluation")
      ->check(WholeNumberOf<std::uint64_t>())
      ->capture_default_str();
  cmd->add_option("--eval-every", opts->eval_every,
                  "steps between validations of the deterministic policy; the best is saved")
      ->check(WholeNumberOf<std::int64_t>())
      ->capture_default_str();
  cmd->add_option("--validation-episodes", opts->validation_episodes, "episodes per validation")
      ->check(WholeNumberOf<int>(1))
      ->capture_default_str();
  cmd->add_option("--validation-seed", opts->validation_seed, "run seed of the validation episodes")
      ->check(WholeNumberOf<std::uint64_t>())
      ->capture_default_str();
  cmd->add_option("--progress-seconds", opts->progress_seconds, "seconds between progress lines")
      ->check(NonNegative())
      ->capture_default_str();
  return Bind(cmd, opts, &RunPretrain);
}

}  // namespace dcada::cli
