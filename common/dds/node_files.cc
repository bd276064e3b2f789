#include "common/dds/node_files.h"

#include <unistd.h>

#include <chrono>

#include "common/core/atomic_file.h"

namespace dcada::dds::internal {
namespace {

using Json = nlohmann::ordered_json;

// per topic this process wrote: samples, serialized bytes, Cyclone's retransmit statistics
Json TopicsJson(const NodeCounters& c) {
  Json j = Json::object();
  for (const auto& [name, t] : c.topics) {
    j[name] = {{"samples", t.samples},
               {"serialized_bytes", t.serialized_bytes},
               {"rexmit_bytes", t.rexmit_bytes},
               {"throttle_count", t.throttle_count}};
  }
  return j;
}

Json ProfileJson(const config::QosProfile& q) {
  return {
      {"profile", q.name},
      {"reliability", q.reliability == config::Reliability::kReliable ? "reliable" : "best_effort"},
      {"history_depth", q.history_depth},
      {"durability",
       q.durability == config::Durability::kVolatile ? "volatile" : "transient_local"},
      {"deadline_ms", q.deadline_ms},
      {"liveliness_lease_ms", q.liveliness_lease_ms},
      {"latency_budget_ms", q.latency_budget_ms},
      {"max_blocking_ms", q.max_blocking_ms}};
}

// per topic read or written: the QoS it was given (its group, its profile's policies) and the
// QoS events of its readers and writers
Json QosJson(const NodeCounters& c, const config::TransportParams& t) {
  Json j = Json::object();
  for (const auto& [name, e] : c.qos_events) {
    config::TopicGroup g = config::TopicGroup::kLogger;
    Json entry;
    if (config::QosTopicGroup(name, &g)) {
      entry["group"] = config::TopicGroupName(g);
      Json q = ProfileJson(config::TopicQosProfile(t, name));
      entry.insert(q.begin(), q.end());
    } else {
      entry["group"] = "control";  // the fixed control QoS (dds_support.h ControlQos)
      entry["profile"] = "control";
    }
    entry["events"] = QosEventsJson(e);
    j[name] = std::move(entry);
  }
  return j;
}

}  // namespace

Json QosEventsJson(const config::QosEvents& e) {
  Json j = Json::object();
  for (const auto& [name, value] : e.Named()) j[std::string(name)] = value;
  return j;
}

Json CountersJson(const NodeCounters& c, const config::TransportParams& t) {
  return {{"received", c.received},
          {"observations", c.observations},
          {"foreign_observations", c.foreign_observations},
          {"actions", c.actions},
          {"dropped", c.dropped},
          {"malformed", c.malformed},
          {"gradient_updates", c.gradient_updates},
          {"accepted_updates", c.accepted_updates},
          {"perturbations", c.perturbations},
          {"steps", c.steps},
          {"batches", c.batches},
          {"lock_steps", c.lock_steps},
          {"fallback_actions", c.fallback_actions},
          {"late_actions", c.late_actions},
          {"resent", c.resent},
          {"repeated_actions", c.repeated_actions},
          {"steps_skipped", c.steps_skipped},
          {"wakeups", c.wakeups},
          {"idle_wakeups", c.idle_wakeups},
          {"step_rtt_p50_us", c.rtt_p50_us},
          {"step_rtt_p99_us", c.rtt_p99_us},
          {"step_rtt_max_us", c.rtt_max_us},
          {"samples_written", c.written},
          {"topics", TopicsJson(c)},
          {"qos", QosJson(c, t)}};
}

void WriteLiveFile(const std::filesystem::path& run_dir, const LiveFile& live) {
  Json j = {{"schema", "dcada.live.v1"}, {"name", live.name},
            {"role", live.role},         {"pid", getpid()},
            {"state", live.state},       {"started_unix_ms", live.started_unix_ms},
            {"unix_ms", live.unix_ms}};
  if (live.progress != nullptr) {
    j["progress"] = {{"steps_used", live.progress->steps_used},
                     {"budget", live.progress->budget},
                     {"nominal_episodes", live.progress->nominal_episodes},
                     {"rollouts", live.progress->rollouts}};
  }
  const NodeCounters& c = *live.counters;
  j["counters"] = {{"received", c.received},
                   {"observations", c.observations},
                   {"actions", c.actions},
                   {"steps", c.steps},
                   {"fallback_actions", c.fallback_actions},
                   {"samples_written", c.written},
                   {"wakeups", c.wakeups},
                   {"topics", TopicsJson(c)}};
  const std::filesystem::path dir = run_dir / "live";
  std::filesystem::create_directories(dir);
  core::WriteFileAtomic(dir / (live.name + ".json"), j.dump(2) + "\n");
}

std::int64_t UnixMillisNow() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace dcada::dds::internal
