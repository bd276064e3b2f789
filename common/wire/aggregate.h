#pragma once
// Error bars over identical runs: the per-channel figures of several wire.json files as mean,
// sample standard deviation, min, max and a 95 % Student t interval of the mean.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace dcada::wire {

/// The two-sided 95 % quantile of Student's t with `df` degrees of freedom (df >= 1).
double StudentT975(std::size_t df);

/// n, mean, sd (n - 1), min, max, ci95 [low, high] of `values` (sd and ci null for n < 2).
nlohmann::ordered_json Describe(const std::vector<double>& values);

/// Reads RUN_DIR/wire.json of every run (throws std::runtime_error naming a missing or invalid
/// file) and describes, per channel, total packets, UDP bytes and RTPS bytes, and the team
/// line's samples on the wire. `runs` lists the directories; an invalid capture is refused.
nlohmann::ordered_json AggregateWire(const std::vector<std::filesystem::path>& runs);

/// The same as a Markdown table (one row per channel and figure).
std::string AggregateMarkdown(const nlohmann::ordered_json& aggregate);

}  // namespace dcada::wire
