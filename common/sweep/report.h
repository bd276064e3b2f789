#pragma once

#include <map>
#include <string>
#include <vector>

#include "common/sweep/run_record.h"

namespace dcada::sweep {

/// A table of formatted cells, rendered into report.md or written as one CSV file.
struct Table {
  std::string name;     ///< CSV file stem ("reward" -> reward.csv); for Markdown a subheading
  std::string caption;  ///< a line under the subheading (Markdown only)
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

/// A part of report.md: a heading, paragraphs and tables.
struct Section {
  std::string title;
  std::vector<std::string> paragraphs;
  std::vector<Table> tables;
};

struct ReportSettings {
  /// per environment, the largest k of "count metric >= k" (warehouse packages, rescue victims);
  /// a larger value seen in the runs extends the range
  std::map<std::string, int> max_count;
  /// thresholds tau of "coverage >= tau" (mapping; its success threshold is 0.75)
  std::vector<double> coverage_thresholds{0.30, 0.35, 0.40, 0.45, 0.50, 0.55, 0.60,
                                          0.65, 0.70, 0.75, 0.80, 0.85, 0.90};
  double confidence = 0.95;  ///< of the seed-paired t-intervals
};

/// The report: Markdown sections with wide tables for reading, and long tables with six
/// decimals for CSV files and plotting (reward, success, progress, h3, threshold, contrasts,
/// ablations, stress, runtime, runs). Deterministic: rows in the order of the config tables
/// (environments, levels, methods, ablations, stress conditions), then by name.
struct Report {
  std::vector<Section> sections;
  std::vector<Table> csv;
};

/// The names of every CSV table BuildReport can write, so that a report directory can be
/// cleared of a previous report's tables.
inline const std::vector<std::string>& ReportTableNames() {
  static const std::vector<std::string> names{"reward",    "success",   "progress",  "h3",
                                              "threshold", "contrasts", "ablations", "stress",
                                              "runtime",   "runs"};
  return names;
}

/// Builds every table from the runs. Groups are (environment, level, method, ablation, stress);
/// each cell aggregates one value per run (seed) as mean ± sample std. The main tables use the
/// clean runs without ablation; the H3 tables, the ablations and the stress conditions their
/// own subsets; a section without runs is left out.
Report BuildReport(const std::vector<RunRecord>& runs, const ReportSettings& settings);

/// report.md: a title, the preamble paragraphs, the sections, then the figures that exist
/// (file names relative to report.md, with a caption each).
std::string RenderMarkdown(const Report& report, const std::vector<std::string>& preamble,
                           const std::vector<std::pair<std::string, std::string>>& figures);

/// One CSV file: the header and rows, cells quoted when they hold a comma or a quote.
std::string RenderCsv(const Table& table);

/// v rounded to `decimals` places ("%.*f"), never "-0.00".
std::string Fixed(double v, int decimals);

}  // namespace dcada::sweep
