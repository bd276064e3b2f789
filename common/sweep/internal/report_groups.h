#pragma once
// internal: the runs of a report grouped by (env, level, method, ablation, stress), aggregates
// over seeds, and the formatting of cells; shared by the files that build the report's sections

#include <cstddef>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/config/method_params.h"
#include "common/sweep/report.h"
#include "common/sweep/run_record.h"

namespace dcada::sweep::internal {

// the level of the targeted suites (docs/SWEEPS.md §Experiments)
inline constexpr const char* kTargetLevel = "H3";
inline constexpr const char* kNone = "none";
inline constexpr const char* kClean = "clean";
// the proposed method, contrasted with the others
inline const std::string kProposed{config::MethodName(config::Method::kDcada)};

// runs of one (env, level, method, ablation, stress), ordered by seed
struct Key {
  std::string env, level, method, ablation, stress;
  // NOLINTNEXTLINE(modernize-use-nullptr): clang-tidy 14 flags the 0 of the synthesized <=>
  auto operator<=>(const Key&) const = default;
};
using Group = std::vector<const RunRecord*>;
using Getter = std::function<std::optional<double>(const RunRecord&)>;

// the groups, and the names found in the order of the config tables (then others by name)
class Index {
 public:
  explicit Index(const std::vector<RunRecord>& runs);

  // null when there is no such run
  const Group* Find(const std::string& env, const std::string& level, const std::string& method,
                    const std::string& ablation, const std::string& stress) const;
  const std::vector<RunRecord>& runs() const { return *runs_; }
  const std::vector<std::string>& envs() const { return envs_; }
  const std::vector<std::string>& levels() const { return levels_; }
  const std::vector<std::string>& methods() const { return methods_; }
  const std::vector<std::string>& ablations() const { return ablations_; }
  const std::vector<std::string>& stresses() const { return stresses_; }

 private:
  const std::vector<RunRecord>* runs_;
  std::map<Key, Group> groups_;
  std::vector<std::string> envs_, levels_, methods_, ablations_, stresses_;
};

// one value per run (seed) of a group: how many, their mean and sample std
struct Cell {
  std::size_t n = 0;
  double mean = 0.0;
  double std = 0.0;
};
// nullopt for no group or no values
std::optional<Cell> Aggregate(const Group* g, const Getter& get);

std::optional<double> Reward(const RunRecord& r);
std::optional<double> Success(const RunRecord& r);
std::optional<double> Progress(const RunRecord& r);
std::optional<double> Episodes(const RunRecord& r);
std::optional<double> Accepted(const RunRecord& r);

// CSV numbers: six decimals
std::string Num(double v);
std::string Num(std::size_t v);
// n, mean, std of a cell ("0", "", "" without one)
void AddCsvCell(std::vector<std::string>* row, const std::optional<Cell>& c);

// "12.34 ± 1.23", "12.34 (n=1)", with " (n=K)" when with_n; "–" for none
std::string CellText(const std::optional<Cell>& c, int decimals, double scale, bool with_n);

// a table whose cells are aggregates; the caption says over how many seeds (or each cell does)
struct CellRow {
  std::vector<std::string> lead;
  std::vector<std::optional<Cell>> cells;
};
Table CellTable(std::string name, std::vector<std::string> header, const std::vector<CellRow>& rows,
                int decimals, double scale, const std::string& what);

// "dcada-m4", "shared"
std::string Variant(const std::string& method, const std::string& ablation);

// the seed-paired differences a - b of a value (seeds in both with a value)
std::vector<double> PairedDiffs(const Group* a, const Group* b, const Getter& get);
// "1.23 [0.45, 2.01] *" (* when the interval excludes 0), "1.23 (n=1)", "–"
std::string ContrastText(const std::vector<double>& diffs, double confidence, int decimals,
                         double scale);
// CSV cells n, mean, lo, hi of a contrast (lo, hi empty for fewer than two pairs)
std::vector<std::string> ContrastCsv(const std::vector<double>& diffs, double confidence);
// "95%"
std::string Percent(double confidence);
// "Δ reward [95% CI]"
std::string CiHeader(const std::string& what, const std::string& conf);

// the sections, each appended to report with its CSV table (nothing when it has no runs)
void AddPerLevel(const Index& ix, Report* report);  // reward, success, progress
void AddTargetLevel(const Index& ix, Report* report);
void AddThresholds(const Index& ix, const ReportSettings& settings, Report* report);
void AddContrasts(const Index& ix, const ReportSettings& settings, Report* report);
void AddAblations(const Index& ix, const ReportSettings& settings, Report* report);
void AddStress(const Index& ix, Report* report);
void AddRuntime(const Index& ix, Report* report);
void AddRunsCsv(const Index& ix, Report* report);

}  // namespace dcada::sweep::internal
