#include "common/sweep/run_record.h"

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>

namespace dcada::sweep {
namespace {

using Json = nlohmann::json;

const Json& Field(const Json& j, const char* key, const std::string& source) {
  const auto it = j.find(key);
  if (it == j.end()) {
    throw std::runtime_error(source + ": field '" + std::string(key) + "' is missing");
  }
  return *it;
}

template <class T>
T Get(const Json& j, const char* key, const std::string& source) {
  const Json& v = Field(j, key, source);
  try {
    return v.get<T>();
  } catch (const Json::exception& e) {
    throw std::runtime_error(source + ": field '" + std::string(key) + "': " + e.what());
  }
}

std::optional<double> GetOptional(const Json& j, const char* key, const std::string& source) {
  if (Field(j, key, source).is_null()) return std::nullopt;
  return Get<double>(j, key, source);
}

}  // namespace

RunRecord ParseRunRecord(std::string_view json_text, const std::string& source) {
  Json j;
  try {
    j = Json::parse(json_text);
  } catch (const Json::exception& e) {
    throw std::runtime_error(source + ": not JSON: " + e.what());
  }
  if (!j.is_object() || j.value("schema", "") != "dcada.run_summary.v1") {
    throw std::runtime_error(source + ": not a run summary (schema dcada.run_summary.v1)");
  }
  RunRecord r;
  r.file = source;
  r.spec.env = Get<std::string>(j, "env", source);
  r.spec.level = Get<std::string>(j, "level", source);
  r.spec.method = Get<std::string>(j, "method", source);
  r.spec.ablation = Get<std::string>(j, "ablation", source);
  r.spec.stress = Get<std::string>(j, "stress", source);
  r.spec.seed = Get<std::uint64_t>(j, "seed", source);
  r.budget = Get<std::uint64_t>(j, "budget", source);
  r.steps_used = Get<std::uint64_t>(j, "steps_used", source);
  r.episodes = Get<std::uint64_t>(j, "episodes", source);
  r.mean_reward = GetOptional(j, "mean_reward", source);
  r.success_rate = GetOptional(j, "success_rate", source);
  r.mean_progress = GetOptional(j, "mean_progress", source);
  r.rollouts = Get<std::uint64_t>(j, "rollouts", source);
  r.scalar_feedback_bytes = Get<std::uint64_t>(j, "scalar_feedback_bytes", source);
  r.published_feedback_bytes = j.contains("published_feedback_bytes")
                                   ? Get<std::uint64_t>(j, "published_feedback_bytes", source)
                                   : 8 * r.rollouts;
  for (const std::uint64_t a : Get<std::vector<std::uint64_t>>(j, "accepted_updates", source)) {
    r.accepted_updates += a;
  }
  const Json& metric = Field(j, "task_metric", source);
  r.task_metric = Get<std::string>(metric, "name", source);
  r.task_metric_values = Get<std::vector<double>>(metric, "values", source);
  r.wall_seconds = Get<double>(j, "wall_seconds", source);
  r.steps_per_second = Get<double>(j, "steps_per_second", source);
  if (j.contains("config_hash")) r.config_hash = Get<std::string>(j, "config_hash", source);
  return r;
}

RunRecord ReadRunRecord(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path.string() + ": cannot read");
  std::ostringstream text;
  text << in.rdbuf();
  return ParseRunRecord(text.str(), path.string());
}

RecordSet LoadRunRecords(const std::vector<std::filesystem::path>& dirs) {
  namespace fs = std::filesystem;
  RecordSet set;
  std::set<std::string> seen;
  for (const fs::path& dir : dirs) {
    if (!fs::is_directory(dir)) throw std::runtime_error(dir.string() + ": not a directory");
    std::vector<fs::path> files;
    for (const auto& entry : fs::recursive_directory_iterator(dir)) {
      if (entry.is_regular_file() && entry.path().filename() == "summary.json") {
        files.push_back(entry.path());
      }
    }
    std::sort(files.begin(), files.end());
    for (const fs::path& file : files) {
      RunRecord r = ReadRunRecord(file);
      std::string key = r.spec.Id();
      key.append("@").append(std::to_string(r.budget));
      if (!seen.insert(key).second) {
        ++set.duplicates;
        continue;
      }
      set.runs.push_back(std::move(r));
    }
  }
  return set;
}

}  // namespace dcada::sweep
