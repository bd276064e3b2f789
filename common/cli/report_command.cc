#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <ostream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "common/cli/commands.h"
#include "common/cli/plot_script.h"
#include "common/cli/policy_source.h"
#include "common/cli/subcommand.h"
#include "common/config/tables.h"
#include "common/core/atomic_file.h"
#include "common/sweep/report.h"
#include "common/sweep/run_record.h"

namespace dcada::cli {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

// the figures deploy/plots/report.py writes, in the order report.md shows them
const std::vector<std::pair<std::string, std::string>>& Figures() {
  static const std::vector<std::pair<std::string, std::string>> figures{
      {"reward_vs_level.png", "Reward vs heterogeneity level (clean), per environment"},
      {"success_vs_level.png", "Success rate vs heterogeneity level (clean)"},
      {"reward_heatmap.png", "Reward heatmaps: method x level"},
      {"success_heatmap.png", "Success-rate heatmaps: method x level"},
      {"h3_bars.png", "Reward per method at H3 (clean)"},
      {"threshold_curves.png", "H3 threshold sensitivity"}};
  return figures;
}

// "main (complete)" for each sweep.json at the top of the directories
std::vector<std::string> SweepNames(const std::vector<fs::path>& dirs) {
  std::vector<std::string> names;
  for (const fs::path& dir : dirs) {
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(dir)) {
      const std::string f = entry.path().filename().string();
      if (f.starts_with("sweep") && entry.path().extension() == ".json") {
        files.push_back(entry.path());
      }
    }
    std::sort(files.begin(), files.end());
    for (const fs::path& file : files) {
      std::ifstream in(file);
      const Json j = Json::parse(in, nullptr, /*allow_exceptions=*/false);
      if (!j.is_object() || !j.contains("plan")) continue;
      std::string name = j["plan"].value("name", file.filename().string());
      if (j["shard"].is_string()) name.append(" shard ").append(j["shard"].get<std::string>());
      name.append(" (").append(j.value("status", "?")).append(")");
      names.push_back(std::move(name));
    }
  }
  return names;
}

std::string Join(const std::vector<std::string>& items) {
  std::string text;
  for (const std::string& item : items) {
    if (!text.empty()) text.append(", ");
    text.append(item);
  }
  return text;
}

}  // namespace

int RunReport(const ReportOptions& opts, std::ostream& out) {
  if (opts.dirs.empty()) throw std::invalid_argument("report: give at least one sweep directory");
  std::vector<fs::path> dirs(opts.dirs.begin(), opts.dirs.end());
  const sweep::RecordSet set = sweep::LoadRunRecords(dirs);
  if (set.runs.empty()) {
    throw std::runtime_error("report: no summary.json under " + Join(opts.dirs));
  }

  // the count thresholds go up to the environment's packages and victims
  sweep::ReportSettings settings;
  settings.max_count["warehouse"] =
      config::LoadEnvParams(sim::EnvKind::kWarehouse).warehouse.num_packages;
  settings.max_count["search_rescue"] =
      config::LoadEnvParams(sim::EnvKind::kSearchRescue).search_rescue.num_victims;
  const sweep::Report report = sweep::BuildReport(set.runs, settings);

  std::set<std::uint64_t> budgets;
  for (const sweep::RunRecord& r : set.runs) budgets.insert(r.budget);
  std::vector<std::string> budget_names;
  budget_names.reserve(budgets.size());
  for (const std::uint64_t b : budgets) budget_names.push_back(std::to_string(b));
  if (budgets.size() > 1) {
    spdlog::warn("report: the runs have different budgets ({}); the tables mix them",
                 Join(budget_names));
  }

  // a fresh set of tables and figures in the report directory
  const fs::path dir = opts.out.empty() ? dirs.front() / "report" : fs::path(opts.out);
  fs::create_directories(dir);
  for (const std::string& name : sweep::ReportTableNames()) fs::remove(dir / (name + ".csv"));
  for (const auto& [file, caption] : Figures()) fs::remove(dir / file);
  Json tables = Json::array();
  for (const sweep::Table& t : report.csv) {
    core::WriteFileAtomic(dir / (t.name + ".csv"), sweep::RenderCsv(t));
    tables.push_back(t.name + ".csv");
  }
  if (opts.plots) {
    RunPlotScript("report", "report.py", {"--csv-dir", dir.string(), "--out", dir.string()},
                  opts.python);
  }
  std::vector<std::pair<std::string, std::string>> figures;
  Json figure_names = Json::array();
  for (const auto& fig : Figures()) {
    if (!fs::exists(dir / fig.first)) continue;
    figures.push_back(fig);
    figure_names.push_back(fig.first);
  }

  std::vector<std::string> preamble;
  std::string sources = std::to_string(set.runs.size());
  sources.append(" runs from ").append(Join(opts.dirs));
  if (set.duplicates > 0) {
    sources.append(" (")
        .append(std::to_string(set.duplicates))
        .append(" found again in another directory and counted once)");
  }
  sources.append("; budget ").append(Join(budget_names)).append(" joint steps per run.");
  if (budgets.size() > 1) sources.append(" **The budgets differ; the tables mix them.**");
  preamble.push_back(std::move(sources));
  const std::vector<std::string> sweeps = SweepNames(dirs);
  if (!sweeps.empty()) preamble.push_back("Sweeps: " + Join(sweeps) + ".");
  preamble.emplace_back(
      "Each cell aggregates one value per run (seed): the run's mean over its counted nominal "
      "episodes. ± is the sample standard deviation over seeds. Every table is also a CSV file "
      "in this directory (six decimals).");
  const fs::path md = dir / "report.md";
  core::WriteFileAtomic(md, sweep::RenderMarkdown(report, preamble, figures));
  spdlog::info("report: {} runs, {} tables, {} figures -> {}", set.runs.size(), tables.size(),
               figures.size(), md.string());

  Json line;
  line["report"] = md.string();
  line["runs"] = set.runs.size();
  line["duplicates"] = set.duplicates;
  line["tables"] = tables;
  line["figures"] = figure_names;
  out << line.dump() << "\n";
  return 0;
}

Subcommand RegisterReport(CLI::App& app) {
  auto opts = std::make_shared<ReportOptions>();
  CLI::App* cmd = app.add_subcommand(
      "report",
      "tables (report.md and CSV) and figures (PNG) from every summary.json under the sweep "
      "directories");
  cmd->add_option("dirs", opts->dirs, "sweep directories (several are merged)")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--out", opts->out, "report directory (default: <first DIR>/report)");
  cmd->add_flag("!--no-plots", opts->plots, "write the tables only");
  cmd->add_option("--python", opts->python,
                  "python3 with matplotlib for the figures (default: /usr/bin/python3)");
  return Bind(cmd, opts, &RunReport);
}

}  // namespace dcada::cli
