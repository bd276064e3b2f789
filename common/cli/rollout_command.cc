#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "common/cli/commands.h"
#include "common/cli/flag_checks.h"
#include "common/cli/policy_source.h"
#include "common/cli/subcommand.h"
#include "common/core/atomic_file.h"
#include "common/core/rng.h"
#include "common/eval/episode.h"
#include "common/eval/summary.h"
#include "common/sim/world.h"

namespace dcada::cli {
namespace {

struct RolloutOptions {
  ExperimentFlags experiment;
  std::string checkpoint;  // overrides the experiment's checkpoint
  bool random_policy = false;
  bool zero_action = false;
  int episodes = 10;
  std::string format = "jsonl";              // jsonl or table
  std::string out_file;                      // also write the JSON lines here (atomically)
  std::vector<std::string> drop_modalities;  // lidar, rgb, depth: as if no robot had it
};

constexpr std::array<const char*, 3> kModalities = {"lidar", "rgb", "depth"};

// the sensor-dependence diagnostic: every robot loses the dropped modalities, so the World
// fills their segments with a missing sensor's neutral values (common/sim/sensors.h); returns
// the dropped ones in layout order, each once
std::vector<std::string> DropModalities(const std::vector<std::string>& names,
                                        sim::TeamSensors* team) {
  std::vector<std::string> dropped;
  for (const char* m : kModalities) {
    if (std::find(names.begin(), names.end(), m) != names.end()) dropped.emplace_back(m);
  }
  for (sim::SensorSuite& s : *team) {
    for (const std::string& m : dropped) {
      if (m == "lidar") s.has_lidar = false;
      if (m == "rgb") s.has_rgb = false;
      if (m == "depth") s.has_depth = false;
    }
  }
  return dropped;
}

nlohmann::ordered_json EpisodeJson(const eval::EpisodeRecord& r) {
  nlohmann::ordered_json j;
  j["episode"] = r.episode;
  j["seed"] = r.seed;
  j["reward"] = r.reward;
  j["success"] = r.success;
  j["progress"] = r.progress;
  j["steps"] = r.steps;
  for (const auto& [name, value] : r.counters) j[name] = value;
  return j;
}

std::string Fixed(double v, int digits) {
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(digits);
  o << v;
  return o.str();
}

// runs the frozen policy; one JSON line per episode and a summary line
int RunRollout(const RolloutOptions& opts, std::ostream& out) {
  if (opts.episodes < 1) throw std::invalid_argument("--episodes must be at least 1");
  if (opts.format != "jsonl" && opts.format != "table") {
    throw std::invalid_argument("--format: unknown value '" + opts.format +
                                "'; allowed: jsonl, table");
  }
  config::Overrides overrides = opts.experiment.ToOverrides();
  if (!opts.checkpoint.empty()) overrides.checkpoint = opts.checkpoint;
  const config::Experiment exp = config::LoadExperiment(opts.experiment.ConfigPath(), overrides);
  sim::TeamSensors sensors = exp.sensors;
  const std::vector<std::string> dropped = DropModalities(opts.drop_modalities, &sensors);
  const sim::World world(exp.env, sensors, exp.stress);
  const PolicyChoice choice = opts.zero_action     ? PolicyChoice::kZeroAction
                              : opts.random_policy ? PolicyChoice::kRandomInit
                                                   : PolicyChoice::kCheckpoint;
  const PolicySource source = ResolvePolicy(exp, choice, !opts.checkpoint.empty());
  auto controller = MakeController(source);
  std::string dropped_text;
  for (const std::string& m : dropped)
    dropped_text.append(dropped_text.empty() ? "" : ", ").append(m);
  spdlog::info("rollout: {} {} {} with {}, {} episodes from seed {}{}", sim::EnvName(exp.env.kind),
               exp.level, exp.stress.name, source.description, opts.episodes, exp.seed,
               dropped.empty() ? std::string() : "; no robot has " + dropped_text);

  // episodes run from seeds derived from (run seed, episode index)
  sim::WorldState state;
  std::vector<eval::EpisodeRecord> records;
  std::string lines;
  const auto start = std::chrono::steady_clock::now();
  for (int e = 0; e < opts.episodes; ++e) {
    const auto index = static_cast<std::uint64_t>(e);
    eval::EpisodeRecord rec =
        eval::RunEpisode(world, core::EpisodeSeed(exp.seed, index), *controller, &state);
    rec.episode = index;
    const std::string line = EpisodeJson(rec).dump();
    lines += line + "\n";
    if (opts.format == "jsonl") out << line << "\n" << std::flush;
    records.push_back(std::move(rec));
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  // summary across episodes
  const eval::EpisodeSummary sum = eval::Summarize(records);
  const eval::MeanStd rw = sum.reward;
  const eval::MeanStd pg = sum.progress;
  nlohmann::ordered_json summary;
  summary["summary"] = true;
  summary["env"] = std::string(sim::EnvName(exp.env.kind));
  summary["world"] = exp.env.world;
  summary["level"] = exp.level;
  summary["stress"] = exp.stress.name;
  summary["dropped_modalities"] = dropped;
  summary["policy"] = source.description;
  summary["seed"] = exp.seed;
  summary["episodes"] = opts.episodes;
  summary["mean_reward"] = rw.mean;
  summary["std_reward"] = rw.std;
  summary["success_rate"] = sum.success_rate;
  summary["mean_progress"] = pg.mean;
  summary["std_progress"] = pg.std;
  summary["mean_steps"] = sum.mean_steps;
  summary["wall_seconds"] = seconds;
  summary["steps_per_second"] = seconds > 0 ? static_cast<double>(sum.total_steps) / seconds : 0.0;
  lines += summary.dump() + "\n";
  if (!opts.out_file.empty()) core::WriteFileAtomic(opts.out_file, lines);

  if (opts.format == "jsonl") {
    out << summary.dump() << "\n";
    return 0;
  }
  out << "| episode | reward | success | progress | steps |\n|---:|---:|:---:|---:|---:|\n";
  for (const auto& r : records) {
    out << "| " << r.episode << " | " << Fixed(r.reward, 1) << " | " << (r.success ? "yes" : "no")
        << " | " << Fixed(r.progress, 3) << " | " << r.steps << " |\n";
  }
  out << "\n"
      << sim::EnvName(exp.env.kind) << " " << exp.level << " (" << exp.stress.name << "), "
      << (dropped.empty() ? std::string() : "without " + dropped_text + ", ") << source.description
      << ": reward " << Fixed(rw.mean, 1) << " ± " << Fixed(rw.std, 1) << ", success "
      << Fixed(100.0 * sum.success_rate, 0) << "%, progress " << Fixed(pg.mean, 3) << " ± "
      << Fixed(pg.std, 3) << ", " << Fixed(summary["steps_per_second"].get<double>(), 0)
      << " joint steps/s\n";
  return 0;
}

}  // namespace

Subcommand RegisterRollout(CLI::App& app) {
  auto opts = std::make_shared<RolloutOptions>();
  CLI::App* cmd = app.add_subcommand(
      "rollout", "run the frozen policy: one JSON line per episode and a summary line");
  AddExperimentFlags(*cmd, &opts->experiment, /*with_seed=*/true);
  cmd->add_option("--episodes", opts->episodes, "number of episodes")->check(WholeNumberOf<int>(1));
  auto* ckpt = cmd->add_option(
      "--checkpoint", opts->checkpoint,
      "policy checkpoint (default: the shipped checkpoint of the environment if present)");
  auto* rnd = cmd->add_flag("--random-policy", opts->random_policy,
                            "use the policy initialised from --seed");
  auto* zero = cmd->add_flag("--zero-action", opts->zero_action,
                             "use a policy that always outputs the zero action");
  ckpt->excludes(rnd)->excludes(zero);
  rnd->excludes(zero);
  cmd->add_option("--format", opts->format, "stdout format: jsonl or table")
      ->check(CLI::IsMember({"jsonl", "table"}));
  cmd->add_option("--out", opts->out_file, "also write the JSON lines to this file");
  cmd->add_option("--drop-modality", opts->drop_modalities,
                  "sensor-dependence diagnostic, repeatable: every robot's segment of this "
                  "modality gets a missing sensor's neutral fill, as if no robot had it (lidar, "
                  "rgb or depth)")
      ->check(CLI::IsMember({"lidar", "rgb", "depth"}))
      ->expected(1)
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  return Bind(cmd, opts, &RunRollout);
}

}  // namespace dcada::cli
