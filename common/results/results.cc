#include "common/results/results.h"

#include <spdlog/version.h>
#include <sys/utsname.h>
#include <unistd.h>

#include <Eigen/Core>
#include <array>
#include <nlohmann/json.hpp>

#include "common/core/atomic_file.h"
#include "common/core/build_info.h"
#include "common/eval/summary.h"
#include "common/protocol/messages.h"
#include "common/security/pki.h"

namespace dcada::results {
namespace {

using Json = nlohmann::ordered_json;

const char* PurposeName(protocol::Purpose p) {
  switch (p) {
    case protocol::Purpose::kNominal:
      return "nominal";
    case protocol::Purpose::kBaseline:
      return "baseline";
    case protocol::Purpose::kCandidate:
      return "candidate";
    case protocol::Purpose::kGradient:
      return "gradient";
  }
  return "unknown";
}

double TaskMetricValue(sim::EnvKind kind, const protocol::RolloutReport& r) {
  switch (kind) {
    case sim::EnvKind::kWarehouse:
      return r.delivered;
    case sim::EnvKind::kSearchRescue:
      return r.rescued;
    case sim::EnvKind::kMapping:
      return r.coverage;
  }
  return 0.0;
}

Json Optional(const std::optional<double>& v) { return v ? Json(*v) : Json(nullptr); }

template <class T, std::size_t N>
Json Array(const std::array<T, N>& a) {
  Json j = Json::array();
  for (const T& x : a) j.push_back(x);
  return j;
}

// the QoS events summed over every topic, then per topic the topics that had any (an
// undisturbed run has none: its summary is the in-process run's)
Json QosEventsJson(const std::map<std::string, config::QosEvents>& events) {
  config::QosEvents total;
  for (const auto& [topic, e] : events) total.Add(e);
  const auto counts = [](const config::QosEvents& e) {
    Json j = Json::object();
    for (const auto& [name, value] : e.Named()) j[std::string(name)] = value;
    return j;
  };
  Json j = counts(total);
  j["topics"] = Json::object();
  for (const auto& [topic, e] : events) {
    if (e.Any()) j["topics"][topic] = counts(e);
  }
  return j;
}

Json RolloutLine(sim::EnvKind kind, const coord::RolloutRecord& r) {
  Json j;
  j["purpose"] = PurposeName(r.purpose);
  const protocol::RolloutReport& rep = r.report;
  if (r.purpose == protocol::Purpose::kNominal) {
    j["episode"] = r.episode;
    j["rollout"] = r.rollout_id;
    j["seed"] = r.seed;
    j["reward"] = rep.ret;
    j["success"] = rep.success;
    j["progress"] = rep.progress;
    j["steps"] = rep.steps;
    j["truncated"] = r.truncated;
    for (const auto& [name, value] : NamedCounters(kind, rep)) j[name] = value;
    if (r.return_broadcast) j["prefix_return"] = rep.prefix_discounted_ret;
    return j;
  }
  j["rollout"] = r.rollout_id;
  if (r.purpose == protocol::Purpose::kGradient) {
    j["episode"] = r.round;
  } else {
    j["decision"] = r.decision;
    j["round"] = r.round;
    j["robot"] = r.robot;
    j["candidate"] = r.candidate;
    j["repeat"] = r.repeat;
  }
  j["seed"] = r.seed;
  j["return"] = rep.ret;
  if (r.purpose == protocol::Purpose::kGradient) j["discounted_return"] = rep.discounted_ret;
  j["steps"] = rep.steps;
  j["success"] = rep.success;
  j["progress"] = rep.progress;
  j["truncated"] = r.truncated;
  return j;
}

Json DecisionLine(std::size_t index, const coord::DecisionRecord& d) {
  Json j;
  j["purpose"] = "decision";
  j["decision"] = index;
  j["round"] = d.round;
  j["robot"] = d.robot;
  j["complete"] = d.complete;
  j["baseline_return"] = d.baseline_return;
  j["best_candidate"] = d.best_candidate;
  j["best_return"] = d.best_return;
  j["accepted"] = d.accepted;
  return j;
}

std::string Host() {
  std::array<char, 256> buf{};
  if (::gethostname(buf.data(), buf.size() - 1) != 0) return "unknown";
  return buf.data();
}

std::string Platform() {
  utsname u{};
  if (::uname(&u) != 0) return "unknown";
  std::string s = u.sysname;
  s.append(" ").append(u.release).append(" ").append(u.machine);
  return s;
}

std::string Version(int major, int minor, int patch) {
  std::string s = std::to_string(major);
  s.append(".").append(std::to_string(minor)).append(".").append(std::to_string(patch));
  return s;
}

}  // namespace

std::vector<std::pair<std::string, double>> NamedCounters(sim::EnvKind kind,
                                                          const protocol::RolloutReport& r) {
  switch (kind) {
    case sim::EnvKind::kWarehouse:
      return {{"delivered", r.delivered},
              {"picked_up", r.picked_up},
              {"collisions", r.collisions},
              {"rejected_moves", r.rejected_moves}};
    case sim::EnvKind::kSearchRescue:
      return {{"found", r.found},
              {"rescued", r.rescued},
              {"health_rescued", r.health_rescued},
              {"coverage", r.coverage},
              {"collisions", r.collisions},
              {"rejected_moves", r.rejected_moves}};
    case sim::EnvKind::kMapping:
      return {{"coverage", r.coverage},
              {"explored_cells", r.explored_cells},
              {"collisions", r.collisions},
              {"rejected_moves", r.rejected_moves}};
  }
  return {};
}

std::string TaskMetricName(sim::EnvKind kind) {
  switch (kind) {
    case sim::EnvKind::kWarehouse:
      return "delivered";
    case sim::EnvKind::kSearchRescue:
      return "rescued";
    case sim::EnvKind::kMapping:
      return "coverage";
  }
  return "unknown";
}

std::string ConfigHashText(const config::Experiment& experiment, const RunInfo& info) {
  std::string text = "dcada.config_hash.v1\nresults_version: ";
  text.append(std::to_string(kResultsVersion)).append("\npolicy: ");
  if (info.policy_sha256.empty()) {
    text.append(info.policy_source);
  } else {
    text.append("sha256:").append(info.policy_sha256);
  }
  text.append("\n").append(config::ExperimentToText(experiment));
  return text;
}

std::string ConfigHash(const config::Experiment& experiment, const RunInfo& info) {
  return security::Sha256Hex(ConfigHashText(experiment, info));
}

RunSummary Summarize(const config::Experiment& exp, const coord::RunLog& log) {
  RunSummary s;
  s.env = std::string(sim::EnvName(exp.env.kind));
  s.world = exp.env.world;
  s.level = exp.level;
  s.method = std::string(config::MethodName(exp.method.kind));
  s.ablation = exp.method.ablation;
  s.stress = exp.stress.name;
  s.seed = exp.seed;
  s.budget = exp.budget;
  s.steps_used = log.steps_used;
  s.steps_nominal = log.steps_nominal;
  s.steps_evaluation = log.steps_evaluation;
  s.steps_gradient = log.steps_gradient;
  s.nominal_episodes = log.nominal_episodes;
  s.truncated_episodes = log.truncated_episodes;
  s.rollouts = log.rollouts.size();
  s.scalar_feedback_bytes = 8 * log.returns_broadcast;
  s.published_feedback_bytes = 8 * s.rollouts;
  s.accepted_updates = log.accepted_updates;
  for (const auto& d : log.decisions) s.decisions += d.complete ? 1 : 0;
  s.rounds = log.rounds;
  s.perturbations = log.perturbations;
  s.eval_seeds = exp.method.eval_seeds;
  s.team_messages = log.team_messages;
  s.checkpoints = log.checkpoints.size();
  s.task_metric = TaskMetricName(exp.env.kind);

  // nominal means over the episodes that were not cut by the budget
  std::vector<double> rewards, progress;
  double successes = 0.0;
  for (const auto& r : log.rollouts) {
    if (r.purpose != protocol::Purpose::kNominal || r.truncated) continue;
    rewards.push_back(r.report.ret);
    progress.push_back(r.report.progress);
    successes += r.report.success ? 1.0 : 0.0;
    s.task_metric_values.push_back(TaskMetricValue(exp.env.kind, r.report));
  }
  s.episodes = rewards.size();
  if (!rewards.empty()) {
    const eval::MeanStd rw = eval::ComputeMeanStd(rewards);
    const eval::MeanStd pg = eval::ComputeMeanStd(progress);
    s.mean_reward = rw.mean;
    s.std_reward = rw.std;
    s.mean_progress = pg.mean;
    s.std_progress = pg.std;
    s.success_rate = successes / static_cast<double>(rewards.size());
  }
  return s;
}

RunSummary FinishSummary(const config::Experiment& experiment,
                         const coord::Coordinator& coordinator, const PeerCounters& peers,
                         double wall_seconds, const RunInfo& info) {
  const coord::RunLog& log = coordinator.log();
  RunSummary s = Summarize(experiment, log);
  s.short_rollout_steps = coordinator.short_rollout_steps();
  s.policy_source = info.policy_source;
  s.config_hash = ConfigHash(experiment, info);
  s.dropped_simulator = peers.dropped_simulator;
  s.dropped_robots = peers.dropped_robots;
  s.fallback_actions = peers.fallback_actions;
  s.qos_events = peers.qos_events;
  s.dropped_coordinator = coordinator.stats().dropped();
  s.gradient_updates = peers.gradient_updates;
  s.wall_seconds = wall_seconds;
  s.steps_per_second =
      wall_seconds > 0.0 ? static_cast<double>(log.steps_used) / wall_seconds : 0.0;
  return s;
}

std::string SummaryJson(const RunSummary& s) {
  Json j;
  j["schema"] = "dcada.run_summary.v1";
  j["env"] = s.env;
  j["world"] = s.world;
  j["level"] = s.level;
  j["method"] = s.method;
  j["ablation"] = s.ablation;
  j["stress"] = s.stress;
  j["seed"] = s.seed;
  j["budget"] = s.budget;
  j["steps_used"] = s.steps_used;
  j["steps_by_purpose"] = {{"nominal", s.steps_nominal},
                           {"evaluation", s.steps_evaluation},
                           {"gradient", s.steps_gradient}};
  j["episodes"] = s.episodes;
  j["nominal_episodes_run"] = s.nominal_episodes;
  j["truncated_episodes"] = s.truncated_episodes;
  j["mean_reward"] = Optional(s.mean_reward);
  j["std_reward"] = Optional(s.std_reward);
  j["success_rate"] = Optional(s.success_rate);
  j["mean_progress"] = Optional(s.mean_progress);
  j["std_progress"] = Optional(s.std_progress);
  j["rollouts"] = s.rollouts;
  j["scalar_feedback_bytes"] = s.scalar_feedback_bytes;
  j["published_feedback_bytes"] = s.published_feedback_bytes;
  j["accepted_updates"] = Array(s.accepted_updates);
  j["decisions"] = s.decisions;
  j["rounds"] = s.rounds;
  j["perturbations"] = s.perturbations;
  j["gradient_updates"] = Array(s.gradient_updates);
  j["eval_seeds"] = s.eval_seeds;
  j["short_rollout_steps"] = s.short_rollout_steps;
  j["team_messages"] = s.team_messages;
  j["checkpoints"] = s.checkpoints;
  j["dropped_messages"] = {{"simulator", s.dropped_simulator},
                           {"robots", s.dropped_robots},
                           {"coordinator", s.dropped_coordinator}};
  j["fallback_actions"] = s.fallback_actions;
  j["qos_events"] = QosEventsJson(s.qos_events);
  j["task_metric"] = {{"name", s.task_metric}, {"values", s.task_metric_values}};
  j["policy"] = s.policy_source;
  j["config_hash"] = s.config_hash;
  j["wall_seconds"] = s.wall_seconds;
  j["steps_per_second"] = s.steps_per_second;
  return j.dump(2).append("\n");
}

std::string EpisodesJsonl(sim::EnvKind kind, const coord::RunLog& log) {
  std::string out;
  const auto& rollouts = log.rollouts;
  for (std::size_t k = 0; k < rollouts.size(); ++k) {
    const coord::RolloutRecord& r = rollouts[k];
    out.append(RolloutLine(kind, r).dump()).append("\n");
    // a decision's line follows its last rollout
    const bool last_of_decision =
        r.decision >= 0 && (k + 1 == rollouts.size() || rollouts[k + 1].decision != r.decision);
    if (last_of_decision) {
      const auto d = static_cast<std::size_t>(r.decision);
      out.append(DecisionLine(d, log.decisions[d]).dump()).append("\n");
    }
  }
  return out;
}

std::string RolloutLineText(sim::EnvKind kind, const coord::RolloutRecord& record) {
  return RolloutLine(kind, record).dump().append("\n");
}

std::string DecisionLineText(std::size_t index, const coord::DecisionRecord& decision) {
  return DecisionLine(index, decision).dump().append("\n");
}

std::string MetadataJson(const config::Experiment& exp, const RunInfo& info) {
  Json j;
  j["schema"] = "dcada.run_metadata.v1";
  j["timestamp"] = core::UtcNow();
  j["host"] = Host();
  j["platform"] = Platform();
  j["compiler"] = core::CompilerVersion();
  j["libraries"] = {
      {"eigen", Version(EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION)},
      {"protobuf", DCADA_PROTOBUF_VERSION},
      {"spdlog", Version(SPDLOG_VER_MAJOR, SPDLOG_VER_MINOR, SPDLOG_VER_PATCH)},
      {"nlohmann_json", Version(NLOHMANN_JSON_VERSION_MAJOR, NLOHMANN_JSON_VERSION_MINOR,
                                NLOHMANN_JSON_VERSION_PATCH)}};
  j["git_revision"] = core::GitRevision();
  j["command_line"] = info.command_line;
  j["policy"] = info.policy_source;
  j["world"] = exp.env.world;
  j["config_hash"] = ConfigHash(exp, info);
  j["config"] = config::ExperimentToText(exp);
  return j.dump(2).append("\n");
}

void StartRunFiles(const std::filesystem::path& dir, const config::Experiment& experiment,
                   const RunInfo& info) {
  std::filesystem::create_directories(dir);
  std::filesystem::remove(dir / "summary.json");
  core::WriteFileAtomic(dir / "metadata.json", MetadataJson(experiment, info));
}

void WriteRunFiles(const std::filesystem::path& dir, const config::Experiment& experiment,
                   const coord::RunLog& log, const RunSummary& summary) {
  core::WriteFileAtomic(dir / "episodes.jsonl", EpisodesJsonl(experiment.env.kind, log));
  core::WriteFileAtomic(dir / "summary.json", SummaryJson(summary));
}

}  // namespace dcada::results
