#include "common/sweep/qos_table.h"

#include <algorithm>

#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace dcada::sweep {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

std::optional<Json> ReadJson(const fs::path& path) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  try {
    return Json::parse(in);
  } catch (const Json::exception& e) {
    throw std::runtime_error(path.string() + ": " + e.what());
  }
}

template <typename T>
T Get(const Json& j, const char* key, T fallback) {
  if (!j.is_object() || !j.contains(key) || j[key].is_null()) return fallback;
  return j[key].get<T>();
}

std::optional<double> Optional(const Json& j, const char* key) {
  if (!j.contains(key) || !j[key].is_number()) return std::nullopt;
  return j[key].get<double>();
}

// the channel group of a topic by its name (common/dds/node.h)
std::uint64_t* Group(ChannelBytes* b, const std::string& topic) {
  if (topic.rfind("dcada_world_", 0) == 0) return &b->world;
  if (topic.rfind("dcada_team_", 0) == 0) return &b->team;
  if (topic.rfind("dcada_log_", 0) == 0) return &b->logger;
  return nullptr;
}

std::string Num(double v, int decimals) { return Fixed(v, decimals); }
std::string Num(std::optional<double> v, int decimals) { return v ? Fixed(*v, decimals) : ""; }
std::string Num(std::uint64_t v) { return std::to_string(v); }

// every field of ReadQosRow; *reading names the file being read, for errors
QosRow ReadRow(const fs::path& run_dir, fs::path* reading) {
  QosRow row;
  *reading = run_dir / "summary.json";
  if (const auto s = ReadJson(run_dir / "summary.json")) {
    row.ok = true;
    row.steps = Get<std::uint64_t>(*s, "steps_used", 0);
    row.wall_s = Get<double>(*s, "wall_seconds", 0.0);
    row.steps_per_s = Get<double>(*s, "steps_per_second", 0.0);
    row.reward = Optional(*s, "mean_reward");
    row.success = Optional(*s, "success_rate");
    row.progress = Optional(*s, "mean_progress");
  }
  if (const auto p = ReadJson(*reading = run_dir / "processes.json")) {
    if (!row.ok) row.error = Get<std::string>(*p, "message", "no summary.json");
    row.security = Get<std::string>(*p, "security", "off");
    if (row.ok) row.setup_s = std::max(0.0, Get<double>(*p, "wall_s", 0.0) - row.wall_s);
  } else if (!row.ok) {
    row.error = "not run";
  }
  std::error_code ec;
  if (fs::is_directory(run_dir / "proc", ec)) {
    for (const auto& entry : fs::directory_iterator(run_dir / "proc")) {
      if (entry.path().extension() != ".json") continue;
      const auto j = ReadJson(*reading = entry.path());
      if (!j || !j->contains("counters")) continue;
      const Json& c = (*j)["counters"];
      if (entry.path().stem() == "sim_server") {
        row.rtt_p50_us = Get<double>(c, "step_rtt_p50_us", 0.0);
        row.rtt_p99_us = Get<double>(c, "step_rtt_p99_us", 0.0);
        row.rtt_max_us = Get<double>(c, "step_rtt_max_us", 0.0);
        row.fallback_actions = Get<std::uint64_t>(c, "fallback_actions", 0);
        row.late_actions = Get<std::uint64_t>(c, "late_actions", 0);
      }
      if (!c.contains("topics")) continue;
      for (const auto& [topic, t] : c["topics"].items()) {
        const auto bytes = Get<std::uint64_t>(t, "rexmit_bytes", 0);
        if (std::uint64_t* g = Group(&row.rexmit, topic)) *g += bytes;
        row.rexmit.total += bytes;
      }
    }
  }
  if (const auto w = ReadJson(*reading = run_dir / "wire.json")) {
    ChannelBytes b;
    for (const auto& [name, ch] : (*w)["channels"].items()) {
      const auto bytes = ch["total"]["rtps_bytes"].get<std::uint64_t>();
      b.total += bytes;
      if (name == "observation" || name == "action" || name == "rollout_start" ||
          name == "world_other") {
        b.world += bytes;
      } else if (name == "team") {
        b.team += bytes;
      } else if (name == "logger") {
        b.logger += bytes;
      } else if (name == "discovery") {
        b.discovery += bytes;
      }
    }
    row.wire = b;
  }
  return row;
}

}  // namespace

QosRow ReadQosRow(const fs::path& run_dir) {
  fs::path reading;
  try {
    return ReadRow(run_dir, &reading);
  } catch (const Json::exception& e) {
    // a field of the wrong type: name the file
    throw std::runtime_error(reading.string() + ": " + e.what());
  }
}

Table QosTable(const std::vector<QosRow>& rows) {
  Table t;
  t.name = "qos_sweep";
  t.header = {"variant",
              "transport",
              "world_qos",
              "action_timeout_ms",
              "security",
              "status",
              "steps",
              "wall_s",
              "setup_s",
              "steps_per_s",
              "rtt_p50_us",
              "rtt_p99_us",
              "rtt_max_us",
              "fallback_actions",
              "late_actions",
              "wire_world_bytes",
              "wire_team_bytes",
              "wire_logger_bytes",
              "wire_discovery_bytes",
              "wire_total_bytes",
              "rexmit_world_bytes",
              "rexmit_team_bytes",
              "rexmit_logger_bytes",
              "mean_reward",
              "success_rate",
              "mean_progress"};
  for (const QosRow& r : rows) {
    const auto wire = [&](std::uint64_t ChannelBytes::*field) {
      return r.wire ? std::to_string((*r.wire).*field) : std::string();
    };
    t.rows.push_back({r.variant,
                      r.transport,
                      r.world_qos,
                      Num(r.action_timeout_ms, 1),
                      r.security,
                      r.ok ? "ok" : "failed",
                      Num(r.steps),
                      Num(r.wall_s, 3),
                      Num(r.setup_s, 3),
                      Num(r.steps_per_s, 1),
                      Num(r.rtt_p50_us, 1),
                      Num(r.rtt_p99_us, 1),
                      Num(r.rtt_max_us, 1),
                      Num(r.fallback_actions),
                      Num(r.late_actions),
                      wire(&ChannelBytes::world),
                      wire(&ChannelBytes::team),
                      wire(&ChannelBytes::logger),
                      wire(&ChannelBytes::discovery),
                      wire(&ChannelBytes::total),
                      Num(r.rexmit.world),
                      Num(r.rexmit.team),
                      Num(r.rexmit.logger),
                      Num(r.reward, 6),
                      Num(r.success, 6),
                      Num(r.progress, 6)});
  }
  return t;
}

Table QosMarkdownTable(const std::vector<QosRow>& rows) {
  Table t;
  t.name = "qos_sweep";
  t.header = {"variant",        "security",      "steps/s",      "setup s", "RTT p50 ms",
              "RTT p99 ms",     "fallbacks",     "world B/step", "team B",  "discovery B",
              "rexmit world B", "rexmit team B", "reward",       "success", "progress"};
  for (const QosRow& r : rows) {
    if (!r.ok) {
      std::vector<std::string> cells(t.header.size(), "");
      cells[0] = r.variant;
      cells[1] = "failed: " + r.error;
      t.rows.push_back(std::move(cells));
      continue;
    }
    const std::string per_step =
        r.wire && r.steps > 0
            ? Fixed(static_cast<double>(r.wire->world) / static_cast<double>(r.steps), 0)
            : "-";
    t.rows.push_back(
        {r.variant, r.security, Fixed(r.steps_per_s, 0), Fixed(r.setup_s, 2),
         Fixed(r.rtt_p50_us / 1000.0, 2), Fixed(r.rtt_p99_us / 1000.0, 2),
         std::to_string(r.fallback_actions), per_step, r.wire ? std::to_string(r.wire->team) : "-",
         r.wire ? std::to_string(r.wire->discovery) : "-", std::to_string(r.rexmit.world),
         std::to_string(r.rexmit.team), r.reward ? Fixed(*r.reward, 1) : "-",
         r.success ? Fixed(*r.success, 3) : "-", r.progress ? Fixed(*r.progress, 3) : "-"});
  }
  return t;
}

std::string QosJsonLines(const std::vector<QosRow>& rows) {
  std::string out;
  const auto bytes = [](const ChannelBytes& b) {
    return nlohmann::ordered_json{{"world", b.world},
                                  {"team", b.team},
                                  {"logger", b.logger},
                                  {"discovery", b.discovery},
                                  {"total", b.total}};
  };
  const auto opt = [](std::optional<double> v) {
    return v ? nlohmann::ordered_json(*v) : nlohmann::ordered_json();
  };
  for (const QosRow& r : rows) {
    nlohmann::ordered_json j{
        {"variant", r.variant},
        {"description", r.description},
        {"transport", r.transport},
        {"world_qos", r.world_qos},
        {"action_timeout_ms", r.action_timeout_ms},
        {"security", r.security},
        {"ok", r.ok},
        {"error", r.error},
        {"steps", r.steps},
        {"wall_s", r.wall_s},
        {"setup_s", r.setup_s},
        {"steps_per_s", r.steps_per_s},
        {"step_rtt_p50_us", r.rtt_p50_us},
        {"step_rtt_p99_us", r.rtt_p99_us},
        {"step_rtt_max_us", r.rtt_max_us},
        {"fallback_actions", r.fallback_actions},
        {"late_actions", r.late_actions},
        {"wire_rtps_bytes", r.wire ? bytes(*r.wire) : nlohmann::ordered_json()},
        {"rexmit_bytes", bytes(r.rexmit)},
        {"mean_reward", opt(r.reward)},
        {"success_rate", opt(r.success)},
        {"mean_progress", opt(r.progress)}};
    out.append(j.dump()).append("\n");
  }
  return out;
}

}  // namespace dcada::sweep
