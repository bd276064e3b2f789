// the sections per heterogeneity level and at H3: reward, success, progress, H3 progress and
// success, threshold sensitivity
#include <algorithm>
#include <cmath>

#include "common/sweep/internal/report_groups.h"

namespace dcada::sweep::internal {
namespace {

// the env's thresholds: counts 1..N or coverage fractions, with their column labels
struct Thresholds {
  std::string metric;
  std::vector<double> values;
  std::vector<std::string> labels;
};
Thresholds ThresholdsOf(const std::string& env, const std::vector<const Group*>& groups,
                        const ReportSettings& settings) {
  Thresholds t;
  double largest = 0.0;
  for (const Group* g : groups) {
    for (const RunRecord* r : *g) {
      t.metric = r->task_metric;
      for (const double v : r->task_metric_values) largest = std::max(largest, v);
    }
  }
  if (t.metric == "coverage") {
    t.values = settings.coverage_thresholds;
    for (const double v : t.values) t.labels.push_back(std::string("≥").append(Fixed(v, 2)));
    return t;
  }
  const auto it = settings.max_count.find(env);
  int n = it == settings.max_count.end() ? 0 : it->second;
  n = std::max({n, static_cast<int>(std::floor(largest)), 1});
  for (int k = 1; k <= n; ++k) {
    t.values.push_back(k);
    t.labels.push_back(std::string("≥").append(std::to_string(k)));
  }
  return t;
}

// share of a run's counted episodes whose metric reaches the threshold
Getter ShareAtLeast(double threshold) {
  return [threshold](const RunRecord& r) -> std::optional<double> {
    if (r.task_metric_values.empty()) return std::nullopt;
    const auto hits = std::count_if(r.task_metric_values.begin(), r.task_metric_values.end(),
                                    [&](double v) { return v >= threshold; });
    return static_cast<double>(hits) / static_cast<double>(r.task_metric_values.size());
  };
}

// one table per environment: methods x levels, clean runs without ablation
void ByLevel(const Index& ix, const std::string& title, const std::string& csv_name,
             const std::string& what, const Getter& get, int decimals, double scale,
             Report* report) {
  Section section{title + " (clean, per level)", {}, {}};
  Table csv{csv_name, "", {"env", "method", "level", "n", "mean", "std"}, {}};
  for (const std::string& env : ix.envs()) {
    std::vector<CellRow> rows;
    for (const std::string& method : ix.methods()) {
      CellRow row{{method}, {}};
      bool any = false;
      for (const std::string& level : ix.levels()) {
        const auto c = Aggregate(ix.Find(env, level, method, kNone, kClean), get);
        row.cells.push_back(c);
        any = any || c.has_value();
        if (!c) continue;
        std::vector<std::string> line{env, method, level};
        AddCsvCell(&line, c);
        csv.rows.push_back(std::move(line));
      }
      if (any) rows.push_back(std::move(row));
    }
    if (rows.empty()) continue;
    std::vector<std::string> header{"method"};
    header.insert(header.end(), ix.levels().begin(), ix.levels().end());
    section.tables.push_back(CellTable(env, header, rows, decimals, scale, what));
  }
  if (section.tables.empty()) return;
  report->sections.push_back(std::move(section));
  report->csv.push_back(std::move(csv));
}

}  // namespace

void AddPerLevel(const Index& ix, Report* report) {
  ByLevel(ix, "Reward", "reward", "mean nominal-episode reward", Reward, 2, 1.0, report);
  ByLevel(ix, "Success rate", "success", "success rate of the nominal episodes (%)", Success, 1,
          100.0, report);
  ByLevel(ix, "Progress", "progress", "mean progress of the nominal episodes", Progress, 3, 1.0,
          report);
}

// H3, clean: progress and success of every method
void AddTargetLevel(const Index& ix, Report* report) {
  Section section{"H3: progress and success (clean)", {}, {}};
  Table md{
      "", "", {"env", "method", "seeds", "episodes/run", "reward", "progress", "success (%)"}, {}};
  Table csv{"h3",
            "",
            {"env", "method", "n", "episodes_mean", "reward_mean", "reward_std", "progress_mean",
             "progress_std", "success_mean", "success_std"},
            {}};
  for (const std::string& env : ix.envs()) {
    for (const std::string& method : ix.methods()) {
      const Group* g = ix.Find(env, kTargetLevel, method, kNone, kClean);
      if (g == nullptr) continue;
      const auto episodes = Aggregate(g, Episodes);
      const auto reward = Aggregate(g, Reward);
      const auto progress = Aggregate(g, Progress);
      const auto success = Aggregate(g, Success);
      md.rows.push_back({env, method, std::to_string(g->size()),
                         episodes ? Fixed(episodes->mean, 1) : "–", CellText(reward, 2, 1.0, false),
                         CellText(progress, 3, 1.0, false), CellText(success, 1, 100.0, false)});
      std::vector<std::string> line{env, method, Num(g->size()),
                                    episodes ? Num(episodes->mean) : ""};
      for (const auto& c : {reward, progress, success}) {
        line.push_back(c ? Num(c->mean) : "");
        line.push_back(c ? Num(c->std) : "");
      }
      csv.rows.push_back(std::move(line));
    }
  }
  if (md.rows.empty()) return;
  section.paragraphs.emplace_back(
      "Mean ± std over the seeds; episodes/run counts the nominal episodes that were not cut "
      "by the budget (DC-Ada spends most of its budget on evaluation rollouts).");
  section.tables.push_back(std::move(md));
  report->sections.push_back(std::move(section));
  report->csv.push_back(std::move(csv));
}

void AddThresholds(const Index& ix, const ReportSettings& settings, Report* report) {
  Section section{"H3 threshold sensitivity (clean)", {}, {}};
  section.paragraphs.emplace_back(
      "For each run, the share of its counted nominal episodes whose task metric reaches the "
      "threshold (warehouse: delivered ≥ k; search and rescue: rescued ≥ k; mapping: coverage "
      "≥ tau); then mean ± std over the seeds, in %.");
  Table csv{"threshold", "", {"env", "method", "metric", "threshold", "n", "mean", "std"}, {}};
  for (const std::string& env : ix.envs()) {
    std::vector<const Group*> groups;
    std::vector<std::string> methods;
    for (const std::string& method : ix.methods()) {
      if (const Group* g = ix.Find(env, kTargetLevel, method, kNone, kClean)) {
        groups.push_back(g);
        methods.push_back(method);
      }
    }
    if (groups.empty()) continue;
    const Thresholds th = ThresholdsOf(env, groups, settings);
    std::vector<CellRow> rows;
    for (std::size_t m = 0; m < groups.size(); ++m) {
      CellRow row{{methods[m]}, {}};
      for (const double t : th.values) {
        const auto c = Aggregate(groups[m], ShareAtLeast(t));
        row.cells.push_back(c);
        std::vector<std::string> line{env, methods[m], th.metric, Num(t)};
        AddCsvCell(&line, c);
        csv.rows.push_back(std::move(line));
      }
      rows.push_back(std::move(row));
    }
    std::vector<std::string> header{"method"};
    header.insert(header.end(), th.labels.begin(), th.labels.end());
    section.tables.push_back(
        CellTable(env, header, rows, 1, 100.0,
                  std::string("episodes with ").append(th.metric).append(" ≥ threshold (%)")));
  }
  if (section.tables.empty()) return;
  report->sections.push_back(std::move(section));
  report->csv.push_back(std::move(csv));
}

}  // namespace dcada::sweep::internal
