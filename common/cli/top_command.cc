// `dcada top RUN_DIR`: a live view of a distributed run from the files its processes write
// (RUN/live/<name>.json about once a second, proc/<name>.json at exit, restarts.jsonl,
// summary.json): no DDS participant joins the run (docs/DISTRIBUTED.md §dcada top)
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <thread>

#include "common/cli/subcommand.h"
#include "common/launch/stop_signals.h"

namespace dcada::cli {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

struct TopOptions {
  std::string run_dir;
  double interval_s = 1.0;
  bool once = false;
  bool json = false;
};

// a JSON file, or nullopt when it is missing or half-written (the files are written atomically,
// so only a missing one is expected)
std::optional<Json> ReadJson(const fs::path& path) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  Json j = Json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return std::nullopt;
  return j;
}

std::uint64_t CountLines(const fs::path& path) {
  std::ifstream in(path);
  std::uint64_t n = 0;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty()) ++n;
  }
  return n;
}

std::uint64_t U64(const Json& j, const char* key) {
  return j.contains(key) && j[key].is_number() ? j[key].get<std::uint64_t>() : 0;
}

// the processes of a run in their launch order, then any other name
const std::vector<std::string>& ProcessOrder() {
  static const std::vector<std::string> order{"sim_server", "robot0", "robot1",
                                              "robot2",     "robot3", "coordinator"};
  return order;
}

// one look at the run directory
struct Snapshot {
  std::int64_t unix_ms = 0;
  std::map<std::string, std::pair<std::uint64_t, std::uint64_t>> topic_totals;  // samples, bytes
  std::uint64_t steps_used = 0;
};

double Rate(double delta, double seconds) { return seconds > 0 ? delta / seconds : 0.0; }

// what is printed (run, processes, topics) from dir, its totals into out (cleared first);
// rates against previous when given
Json Look(const fs::path& dir, const Snapshot* previous, Snapshot* out) {
  Snapshot& s = *out;
  s.topic_totals.clear();
  Json view = Json::object();
  s.unix_ms = std::chrono::duration_cast<std::chrono::milliseconds>(
                  std::chrono::system_clock::now().time_since_epoch())
                  .count();
  std::map<std::string, Json> live, final_proc;
  for (const auto& [sub, files] : {std::pair{"live", &live}, std::pair{"proc", &final_proc}}) {
    if (!fs::is_directory(dir / sub)) continue;
    for (const fs::directory_entry& e : fs::directory_iterator(dir / sub)) {
      if (e.path().extension() != ".json") continue;
      if (const auto j = ReadJson(e.path())) (*files)[e.path().stem().string()] = *j;
    }
  }
  const auto summary = ReadJson(dir / "summary.json");

  // the run: budget, steps, episodes from the coordinator's live file (or summary.json)
  Json run = {{"dir", dir.string()}};
  std::uint64_t budget = 0, episodes = 0, rollouts = 0;
  double started_ms = 0;
  if (live.count("coordinator") && live["coordinator"].contains("progress")) {
    const Json& p = live["coordinator"]["progress"];
    s.steps_used = U64(p, "steps_used");
    budget = U64(p, "budget");
    episodes = U64(p, "nominal_episodes");
    rollouts = U64(p, "rollouts");
    started_ms = static_cast<double>(U64(live["coordinator"], "started_unix_ms"));
  }
  if (summary) {
    s.steps_used = U64(*summary, "steps_used");
    budget = U64(*summary, "budget");
    episodes = U64(*summary, "nominal_episodes_run");
    rollouts = U64(*summary, "rollouts");
  }
  const bool finished = summary.has_value();
  run["state"] = finished ? "finished" : live.empty() ? "waiting" : "running";
  run["steps_used"] = s.steps_used;
  run["budget"] = budget;
  run["budget_used"] =
      budget > 0 ? static_cast<double>(s.steps_used) / static_cast<double>(budget) : 0.0;
  double steps_per_s = 0;
  if (finished) {
    steps_per_s = summary->value("steps_per_second", 0.0);
  } else if (previous != nullptr && s.unix_ms > previous->unix_ms) {
    steps_per_s =
        Rate(static_cast<double>(s.steps_used - std::min(s.steps_used, previous->steps_used)),
             static_cast<double>(s.unix_ms - previous->unix_ms) / 1000.0);
  } else if (started_ms > 0) {
    steps_per_s = Rate(static_cast<double>(s.steps_used),
                       (static_cast<double>(s.unix_ms) - started_ms) / 1000.0);
  }
  run["steps_per_s"] = steps_per_s;
  run["eta_s"] =
      finished || steps_per_s <= 0
          ? Json(finished ? Json(0.0) : Json(nullptr))
          : Json(static_cast<double>(budget - std::min(budget, s.steps_used)) / steps_per_s);
  run["episodes"] = episodes;
  run["rollouts"] = rollouts;
  run["restarts"] = CountLines(dir / "restarts.jsonl");
  view["run"] = run;

  // the processes: live state, the exit status once its proc file is there
  Json procs = Json::array();
  std::vector<std::string> names = ProcessOrder();
  for (const auto& [name, j] : live) {
    if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
  }
  std::map<std::string, std::pair<double, std::uint64_t>> since_start;  // topic: seconds, bytes
  for (const std::string& name : names) {
    const bool has_live = live.count(name) != 0;
    const bool has_final = final_proc.count(name) != 0;
    if (!has_live && !has_final) continue;
    Json p = {{"name", name}};
    if (has_final) {
      p["state"] = final_proc[name].value("status", "?");
    } else {
      p["state"] = live[name].value("state", "?");
    }
    if (has_live) {
      const Json& l = live[name];
      p["pid"] = U64(l, "pid");
      p["age_s"] =
          static_cast<double>(s.unix_ms - static_cast<std::int64_t>(U64(l, "unix_ms"))) / 1000.0;
      const double up_s =
          static_cast<double>(U64(l, "unix_ms") - U64(l, "started_unix_ms")) / 1000.0;
      if (l.contains("counters") && l["counters"].contains("topics")) {
        for (const auto& [topic, t] : l["counters"]["topics"].items()) {
          auto& total = s.topic_totals[topic];
          total.first += U64(t, "samples");
          total.second += U64(t, "serialized_bytes");
          since_start[topic].first = std::max(since_start[topic].first, up_s);
        }
      }
    }
    procs.push_back(p);
  }
  view["processes"] = procs;

  // per topic: the application's samples and serialized bytes, and their rates
  Json topics = Json::object();
  const double dt =
      previous != nullptr ? static_cast<double>(s.unix_ms - previous->unix_ms) / 1000.0 : 0.0;
  for (const auto& [topic, total] : s.topic_totals) {
    double samples_s = 0, bytes_s = 0;
    const auto prev =
        previous != nullptr
            ? previous->topic_totals.find(topic)
            : std::map<std::string, std::pair<std::uint64_t, std::uint64_t>>::const_iterator{};
    if (previous != nullptr && prev != previous->topic_totals.end() && dt > 0) {
      samples_s =
          Rate(static_cast<double>(total.first - std::min(total.first, prev->second.first)), dt);
      bytes_s =
          Rate(static_cast<double>(total.second - std::min(total.second, prev->second.second)), dt);
    } else {
      samples_s = Rate(static_cast<double>(total.first), since_start[topic].first);
      bytes_s = Rate(static_cast<double>(total.second), since_start[topic].first);
    }
    topics[topic] = {{"samples", total.first},
                     {"serialized_bytes", total.second},
                     {"samples_per_s", samples_s},
                     {"bytes_per_s", bytes_s}};
  }
  view["topics"] = topics;
  return view;
}

std::string Fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

void PrintText(const Json& v, std::ostream& out) {
  const Json& r = v["run"];
  out << "dcada top " << r["dir"].get<std::string>() << ": " << r["state"].get<std::string>()
      << "\n";
  out << "steps " << r["steps_used"] << "/" << r["budget"] << " ("
      << Fixed(100.0 * r["budget_used"].get<double>(), 1) << "%), "
      << Fixed(r["steps_per_s"].get<double>(), 0) << " steps/s, ETA "
      << (r["eta_s"].is_null() ? std::string("-") : Fixed(r["eta_s"].get<double>(), 0) + " s")
      << ", episodes " << r["episodes"] << ", rollouts " << r["rollouts"] << ", restarts "
      << r["restarts"] << "\n\n";
  char line[160];
  std::snprintf(line, sizeof line, "%-12s %-8s %8s %7s\n", "process", "state", "pid", "age_s");
  out << line;
  for (const Json& p : v["processes"]) {
    std::snprintf(line, sizeof line, "%-12s %-8s %8s %7s\n", p["name"].get<std::string>().c_str(),
                  p["state"].get<std::string>().c_str(),
                  p.contains("pid") ? std::to_string(p["pid"].get<std::uint64_t>()).c_str() : "-",
                  p.contains("age_s") ? Fixed(p["age_s"].get<double>(), 1).c_str() : "-");
    out << line;
  }
  std::snprintf(line, sizeof line, "\n%-30s %10s %10s %12s %12s\n", "topic (written)", "samples",
                "samples/s", "bytes", "bytes/s");
  out << line;
  for (const auto& [topic, t] : v["topics"].items()) {
    std::snprintf(line, sizeof line, "%-30s %10llu %10s %12llu %12s\n", topic.c_str(),
                  static_cast<unsigned long long>(t["samples"].get<std::uint64_t>()),
                  Fixed(t["samples_per_s"].get<double>(), 1).c_str(),
                  static_cast<unsigned long long>(t["serialized_bytes"].get<std::uint64_t>()),
                  Fixed(t["bytes_per_s"].get<double>(), 0).c_str());
    out << line;
  }
}

int RunTop(const TopOptions& opts, std::ostream& out) {
  const fs::path dir = opts.run_dir;
  if (!(opts.interval_s > 0)) throw std::invalid_argument("--interval: must be positive");
  // two snapshots, the newest and the one before, swapped at each refresh
  Snapshot snapshots[2];
  Snapshot* now = &snapshots[0];
  Snapshot* previous = nullptr;
  const launch::StopSignals stop;
  for (;;) {
    const Json view = Look(dir, previous, now);
    if (opts.json) {
      out << view.dump() << "\n";
    } else {
      if (!opts.once) out << "\x1b[H\x1b[2J";  // home and clear, as top does
      PrintText(view, out);
    }
    out.flush();
    if (opts.once || view["run"]["state"] == "finished") return 0;
    previous = now;
    now = now == &snapshots[0] ? &snapshots[1] : &snapshots[0];
    const auto until =
        std::chrono::steady_clock::now() + std::chrono::duration<double>(opts.interval_s);
    while (std::chrono::steady_clock::now() < until) {
      if (stop.Received() != 0) return 0;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }
}

}  // namespace

Subcommand RegisterTop(CLI::App& app) {
  auto opts = std::make_shared<TopOptions>();
  CLI::App* cmd = app.add_subcommand(
      "top",
      "a live view of a distributed run from its files: steps/s, budget and ETA, episodes, "
      "restarts, each process's state, per-topic samples/s and bytes/s");
  cmd->add_option("run_dir", opts->run_dir, "run directory of dcada launch")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--interval", opts->interval_s, "seconds between refreshes (default 1)");
  cmd->add_flag("--once", opts->once, "print once and exit");
  cmd->add_flag("--json", opts->json, "print each refresh as one JSON line");
  return Bind(cmd, opts, &RunTop);
}

}  // namespace dcada::cli
