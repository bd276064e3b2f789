#include "common/config/experiment.h"

#include <google/protobuf/text_format.h>

#include <limits>
#include <vector>

#include "common/config/config_error.h"
#include "common/config/internal/checker.h"
#include "common/config/internal/convert.h"
#include "common/config/internal/embedded_tables.h"
#include "common/config/internal/transport_fields.h"
#include "common/config/internal/validate.h"
#include "common/config/tables.h"

namespace dcada::config {
namespace {

using internal::Checker;
using internal::Layer;
using internal::Locator;
using internal::Parsed;
using internal::Presence;

// the flags as a config layer
schema::ExperimentConfig FlagsConfig(const Overrides& o) {
  schema::ExperimentConfig c;
  if (o.env) c.set_env(*o.env);
  if (o.world) c.set_world(*o.world);
  if (o.level) c.set_level(*o.level);
  if (o.stress) c.set_stress(*o.stress);
  if (o.method) c.mutable_method()->set_name(*o.method);
  if (o.ablation) c.mutable_method()->set_ablation(*o.ablation);
  if (o.seed) c.set_seed(*o.seed);
  if (o.budget) c.set_budget(*o.budget);
  if (o.checkpoint) c.set_checkpoint(*o.checkpoint);
  if (o.max_batch) c.set_max_batch(*o.max_batch);
  if (o.checkpoint_episodes) c.set_checkpoint_episodes(*o.checkpoint_episodes);
  if (o.transport) c.mutable_transport()->set_profile(*o.transport);
  if (o.world_qos) c.mutable_transport()->set_world_qos(*o.world_qos);
  if (o.team_qos) c.mutable_transport()->set_team_qos(*o.team_qos);
  if (o.logger_qos) c.mutable_transport()->set_logger_qos(*o.logger_qos);
  if (o.action_timeout_ms) c.mutable_transport()->set_action_timeout_ms(*o.action_timeout_ms);
  if (o.resend_ms) c.mutable_transport()->set_resend_ms(*o.resend_ms);
  if (o.interface) c.mutable_transport()->set_interface(*o.interface);
  if (o.peers) {
    c.mutable_transport()->clear_peer();
    for (const std::string& p : *o.peers) c.mutable_transport()->add_peer(p);
  }
  if (o.multicast) c.mutable_transport()->set_multicast(*o.multicast);
  if (o.max_message_size) c.mutable_transport()->set_max_message_size(*o.max_message_size);
  if (o.observation_qos) c.mutable_transport()->set_observation_qos(*o.observation_qos);
  if (o.action_qos) c.mutable_transport()->set_action_qos(*o.action_qos);
  if (o.rollout_qos) c.mutable_transport()->set_rollout_qos(*o.rollout_qos);
  for (const auto& [topic, profile] : o.topic_qos) {
    schema::TopicQosProto* e = c.mutable_transport()->add_topic_qos();
    e->set_topic(topic);
    e->set_profile(profile);
  }
  if (o.qos_file) {
    c.mutable_transport()->set_qos_file(std::filesystem::absolute(*o.qos_file).string());
  }
  return c;
}

std::string SubstituteEnv(std::string path, std::string_view env) {
  constexpr std::string_view kKey = "{env}";
  for (std::size_t at = path.find(kKey); at != std::string::npos;
       at = path.find(kKey, at + env.size())) {
    path.replace(at, kKey.size(), env);
  }
  return path;
}

// the layers of a sub-message of the experiment that files can set (flags cannot)
Locator FileSubLocator(const std::vector<Layer>& top, std::string_view field) {
  Locator locator;
  for (const Layer& layer : top) {
    if (!layer.flags) locator.Add(internal::SubLayer(layer, field));
  }
  return locator;
}

sim::TeamSensors ResolveSensors(const Checker& exp, const schema::ExperimentConfig& merged,
                                std::string* level) {
  const int robots = exp.Size("robots");
  if (robots == 0) {
    *level = exp.OneOf("level", LevelNames());
    return LoadLevel(*level);
  }
  // the listed robots replace the level's suites; the level is then a label
  if (robots != sim::kNumRobots) {
    exp.Fail("robots", std::to_string(robots) + " robots given; exactly " +
                           std::to_string(sim::kNumRobots) + " required");
  }
  *level = exp.String("level");
  if (level->empty()) exp.Fail("level", "must not be empty");
  sim::TeamSensors sensors;
  for (int r = 0; r < robots; ++r) {
    internal::ValidateSuite(exp.Child("robots", r));
    sensors[static_cast<std::size_t>(r)] = internal::SuiteFromProto(merged.robots(r));
  }
  return sensors;
}

sim::StressParams ResolveStress(const std::vector<Layer>& top, const Checker& exp,
                                const schema::ExperimentConfig& merged) {
  const std::string name = exp.OneOf("stress", StressNames());
  const Checker magnitudes = exp.Child("stress_params");
  if (magnitudes.Has("name")) magnitudes.Fail("name", "not allowed; 'stress' names the condition");
  const auto& table = internal::StressTable();
  const int index = internal::FindByName(table.message.stress(), name);
  schema::StressProto stress = table.message.stress(index);
  internal::OverrideMerge(merged.stress_params(), &stress);
  Locator locator = FileSubLocator(top, "stress_params");
  locator.Add(internal::EntryLayer(internal::RootLayer(table), "stress", index));
  internal::ValidateStress(Checker(locator, stress), Presence::kRequired);
  return internal::StressFromProto(stress);
}

MethodParams ResolveMethod(const std::vector<Layer>& top, const schema::MethodConfig& chosen) {
  Locator locator;
  for (const Layer& layer : top) locator.Add(internal::SubLayer(layer, "method"));
  const Checker check(locator, chosen);
  const std::string name = check.OneOf("name", MethodNames());
  const std::string ablation = check.OneOf("ablation", AblationNames());

  const auto& table = internal::MethodTable();
  const int m = internal::FindByName(table.message.method(), name);
  const int a = internal::FindByName(table.message.ablation(), ablation);
  const schema::Ablation& entry = table.message.ablation(a);
  if (entry.has_method() && entry.method() != name) {
    check.Fail("ablation", "ablation '" + ablation + "' applies to method '" + entry.method() +
                               "', not '" + name + "'");
  }
  // the table entry, then the ablation, then the experiment's fields
  schema::MethodConfig merged = table.message.method(m);
  internal::OverrideMerge(entry.overrides(), &merged);
  internal::OverrideMerge(chosen, &merged);
  const Layer table_layer = internal::RootLayer(table);
  locator.Add(internal::SubLayer(internal::EntryLayer(table_layer, "ablation", a), "overrides"));
  locator.Add(internal::EntryLayer(table_layer, "method", m));
  internal::ValidateMethodFields(Checker(locator, merged), name, /*complete=*/true);
  return internal::MethodFromProto(merged);
}

sim::EnvParams ResolveEnv(const std::vector<Layer>& top, const schema::ExperimentConfig& merged,
                          sim::EnvKind kind, const std::string& world) {
  const auto& file = internal::EnvFile(kind, world);
  schema::EnvParamsProto env = file.message;
  internal::OverrideMerge(merged.env_params(), &env);
  Locator locator = FileSubLocator(top, "env_params");
  locator.Add(internal::RootLayer(file));
  internal::ValidateEnv(Checker(locator, env), kind);
  sim::EnvParams params = internal::EnvFromProto(env, kind);
  params.world = world;
  return params;
}

Experiment Resolve(const Parsed<schema::ExperimentConfig>* user, const Overrides& overrides,
                   const std::filesystem::path& base_dir) {
  // defaults, then the user's file, then the flags
  const auto& defaults = internal::DefaultExperiment();
  const schema::ExperimentConfig flags = FlagsConfig(overrides);
  schema::ExperimentConfig merged = defaults.message;
  if (user != nullptr) internal::OverrideMerge(user->message, &merged);
  internal::OverrideMerge(flags, &merged);

  std::vector<Layer> top;
  top.push_back(Layer{"command line", &flags, nullptr, "", true});
  if (user != nullptr) top.push_back(internal::RootLayer(*user));
  top.push_back(internal::RootLayer(defaults));
  Locator locator;
  for (const Layer& layer : top) locator.Add(layer);
  const Checker exp(locator, merged);

  // each part resolved against its table, in the order of the fields
  Experiment e;
  const std::string env_name = exp.OneOf("env", EnvNames());
  sim::EnvKind kind = sim::EnvKind::kMapping;
  sim::ParseEnvName(env_name, &kind);
  e.sensors = ResolveSensors(exp, merged, &e.level);
  e.stress = ResolveStress(top, exp, merged);
  e.method = ResolveMethod(top, merged.method());
  e.seed = exp.UInt("seed", 0, std::numeric_limits<std::uint64_t>::max());
  e.budget = exp.UInt("budget", 1, kMaxBudget);
  const std::string world = exp.OneOf("world", WorldNames());
  e.checkpoint = SubstituteEnv(exp.String("checkpoint", Presence::kOptional), env_name);
  // another world's policies live in checkpoints/<world>/, unless a file or flag names one
  const bool checkpoint_given =
      flags.has_checkpoint() || (user != nullptr && user->message.has_checkpoint());
  if (world != "default" && !checkpoint_given) e.checkpoint = ShippedCheckpoint(kind, world);
  e.env = ResolveEnv(top, merged, kind, world);
  e.transport = internal::ResolveTransport(exp.Child("transport"), base_dir);
  e.max_batch = static_cast<int>(exp.Int("max_batch", {1, kMaxBatch}));
  e.checkpoint_episodes = static_cast<int>(exp.Int("checkpoint_episodes", {0, 1000000}));
  return e;
}

}  // namespace

Experiment LoadExperiment(const std::optional<std::filesystem::path>& file,
                          const Overrides& overrides) {
  if (!file) return Resolve(nullptr, overrides, std::filesystem::current_path());
  const auto user = internal::ParseFile<schema::ExperimentConfig>(*file);
  return Resolve(&user, overrides, std::filesystem::absolute(*file).parent_path());
}

Experiment LoadExperimentText(std::string_view text, std::string_view source,
                              const Overrides& overrides) {
  const auto user = internal::ParseTextAs<schema::ExperimentConfig>(text, std::string(source));
  return Resolve(&user, overrides, std::filesystem::current_path());
}

std::string ExperimentToText(const Experiment& experiment) {
  schema::ExperimentConfig c;
  c.set_env(std::string(sim::EnvName(experiment.env.kind)));
  // printed only when not the default world
  if (experiment.env.world != "default") c.set_world(experiment.env.world);
  c.set_level(experiment.level);
  c.set_stress(experiment.stress.name);
  c.set_seed(experiment.seed);
  c.set_budget(experiment.budget);
  c.set_checkpoint(experiment.checkpoint);
  *c.mutable_method() = internal::MethodToProto(experiment.method);
  *c.mutable_env_params() = internal::EnvToProto(experiment.env);
  for (const sim::SensorSuite& suite : experiment.sensors) {
    *c.add_robots() = internal::SuiteToProto(suite);
  }
  *c.mutable_stress_params() = internal::StressMagnitudesToProto(experiment.stress);
  *c.mutable_transport() = internal::TransportToProto(experiment.transport);
  c.set_max_batch(experiment.max_batch);
  c.set_checkpoint_episodes(experiment.checkpoint_episodes);
  std::string text;
  google::protobuf::TextFormat::PrintToString(c, &text);
  return "# resolved experiment (dcada.schema.ExperimentConfig)\n" + text;
}

std::string ExperimentIdentityText(const Experiment& experiment) {
  Experiment shared = experiment;
  shared.transport.profile.clear();
  shared.transport.interface.clear();
  shared.transport.peers.clear();
  shared.transport.multicast.clear();
  shared.transport.max_message_size = 0;
  return ExperimentToText(shared);
}

}  // namespace dcada::config
