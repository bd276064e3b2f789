#pragma once

#include <string>

#include "common/config/experiment.h"
#include "common/runtime/run_experiment.h"
#include "common/sim/params.h"
#include "coordinator/run_log.h"

namespace dcada::runtime {

/// The name of the threshold-sensitivity metric of an environment: delivered (warehouse),
/// rescued (search_rescue) or coverage (mapping).
std::string TaskMetricName(sim::EnvKind kind);

/// The run's aggregates from the coordinator's log (no timing fields).
RunSummary Summarize(const config::Experiment& experiment, const coord::RunLog& log);

/// summary.json: one JSON object (pretty-printed, fixed key order, stable schema).
std::string SummaryJson(const RunSummary& summary);

/// episodes.jsonl: one line per rollout in the order they ran (nominal episodes, evaluation
/// and gradient rollouts, each with a `purpose`) and one `decision` line after each decision's
/// last rollout. Deterministic: no wall-clock field.
std::string EpisodesJsonl(sim::EnvKind kind, const coord::RunLog& log);

/// metadata.json: time, host, platform, compiler, library versions, git revision, the command
/// line, the policy source and the full resolved config.
std::string MetadataJson(const config::Experiment& experiment, const RunInfo& info);

}  // namespace dcada::runtime
