#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/sweep/plan.h"

namespace dcada::sweep {

/// The fields of one run's summary.json that sweeps and reports use.
struct RunRecord {
  RunSpec spec;
  std::uint64_t budget = 0;
  std::uint64_t steps_used = 0;
  std::uint64_t episodes = 0;                                      ///< counted nominal episodes
  std::optional<double> mean_reward, success_rate, mean_progress;  ///< null: no episode counted
  std::uint64_t rollouts = 0;               ///< every rollout the run executed
  std::uint64_t scalar_feedback_bytes = 0;  ///< 8 per return broadcast on the team channel
  /// 8 per rollout return for every rollout (the published convention); a summary written
  /// before the field (results version 1) gives 8 x rollouts
  std::uint64_t published_feedback_bytes = 0;
  std::uint64_t accepted_updates = 0;  ///< summed over the four robots
  std::string task_metric;             ///< delivered, rescued or coverage
  std::vector<double> task_metric_values;
  double wall_seconds = 0.0;
  double steps_per_second = 0.0;
  std::string config_hash;  ///< results::ConfigHash; empty in a summary written before it
  std::string file;         ///< where it was read from
};

/// Parses a summary.json (schema dcada.run_summary.v1); throws std::runtime_error naming
/// `source` and the field when a field is missing or has the wrong type.
RunRecord ParseRunRecord(std::string_view json_text, const std::string& source);

/// Reads and parses the summary.json at path.
RunRecord ReadRunRecord(const std::filesystem::path& path);

/// The finished runs under some directories.
struct RecordSet {
  std::vector<RunRecord> runs;  ///< one per (run, budget), in the order found
  std::size_t duplicates = 0;   ///< the same run found again (e.g. in two merged sweeps): dropped
};

/// Every summary.json under each directory (recursively; the directories in the order given,
/// the files of each in path order). A run found again with the same budget keeps its first
/// record. Throws std::runtime_error when a directory does not exist or a file does not parse.
RecordSet LoadRunRecords(const std::vector<std::filesystem::path>& dirs);

}  // namespace dcada::sweep
