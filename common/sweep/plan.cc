#include "common/sweep/plan.h"

#include <charconv>
#include <set>
#include <stdexcept>

namespace dcada::sweep {
namespace {

// a whole decimal integer, or nullopt
std::optional<int> ParseInt(std::string_view text) {
  int value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size() || text.empty()) return std::nullopt;
  return value;
}

}  // namespace

std::string RunSpec::Id() const {
  std::string id = env;
  id.append("/").append(level).append("/").append(method);
  if (ablation != "none") id.append("-").append(ablation);
  id.append("/").append(stress).append("/seed").append(std::to_string(seed));
  return id;
}

std::filesystem::path RunSpec::RelativeDir() const { return std::filesystem::path("runs") / Id(); }

std::vector<RunSpec> ExpandPlan(const Plan& plan) {
  std::vector<RunSpec> runs;
  std::set<std::string> seen;
  for (const Product& p : plan.products) {
    for (const std::string& env : p.envs) {
      for (const std::string& level : p.levels) {
        for (const std::string& method : p.methods) {
          for (const std::string& ablation : p.ablations) {
            for (const std::string& stress : p.stresses) {
              for (const std::uint64_t seed : p.seeds) {
                RunSpec run{env, level, method, ablation, stress, seed};
                if (seen.insert(run.Id()).second) runs.push_back(std::move(run));
              }
            }
          }
        }
      }
    }
  }
  return runs;
}

Shard ParseShard(std::string_view text) {
  const std::size_t slash = text.find('/');
  const std::optional<int> k =
      slash == std::string_view::npos ? std::nullopt : ParseInt(text.substr(0, slash));
  const std::optional<int> n =
      slash == std::string_view::npos ? std::nullopt : ParseInt(text.substr(slash + 1));
  if (!k || !n) {
    throw std::invalid_argument("--shard: '" + std::string(text) +
                                "' is not K/N (e.g. 1/2: the first of two shards)");
  }
  if (*n < 1 || *k < 1 || *k > *n) {
    throw std::invalid_argument("--shard: '" + std::string(text) +
                                "': need 1 <= K <= N and N >= 1");
  }
  return Shard{*k, *n};
}

std::vector<RunSpec> SelectShard(const std::vector<RunSpec>& runs, const Shard& shard) {
  std::vector<RunSpec> part;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (shard.Contains(i)) part.push_back(runs[i]);
  }
  return part;
}

}  // namespace dcada::sweep
