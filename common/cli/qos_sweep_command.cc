// `dcada qos-sweep`: one experiment under several transport variants, side by side
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "common/cli/commands.h"
#include "common/cli/flag_checks.h"
#include "common/cli/plot_script.h"
#include "common/cli/policy_source.h"
#include "common/cli/subcommand.h"
#include "common/config/config_error.h"
#include "common/core/atomic_file.h"
#include "common/sim/params.h"
#include "common/sweep/qos_plan.h"
#include "common/sweep/qos_table.h"
#include "common/wire/live_capture.h"

namespace dcada::cli {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

constexpr const char* kDefaultVariants = "configs/transport/qos_sweep.pbtxt";

struct QosSweepOptions {
  LaunchOptions launch;  // the base run: --base (its config), --method, --budget, --bin-dir
  std::string profiles;  // "a,b,c": variants of the variants file; empty: all of them
  std::string variants;  // default configs/transport/qos_sweep.pbtxt
  std::string out;       // DIR/runs/<variant>/, DIR/qos_sweep.{csv,md,jsonl,json,png}
  bool keep_pcap = false;
  bool plots = true;
  std::string python;
  std::string command_line;
};

fs::path VariantsFile(const QosSweepOptions& opts) {
  if (!opts.variants.empty()) return opts.variants;
  if (const auto found = FindCheckpoint(kDefaultVariants)) return *found;
  throw std::invalid_argument(std::string("--variants: ") + kDefaultVariants +
                              " not found here (run from the repository or set DCADA_HOME)");
}

std::string ReadText(const fs::path& path) {
  std::ifstream in(path);
  if (!in) return "";
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// a variant is done when its directory holds this very experiment's results, launched with
// the same security
bool Finished(const fs::path& dir, const std::string& experiment_text, bool capture,
              const std::string& security) {
  return fs::exists(dir / "summary.json") && (!capture || fs::exists(dir / "wire.json")) &&
         ReadText(dir / "experiment.pbtxt") == experiment_text &&
         sweep::ReadQosRow(dir).security == security;
}

std::string Duration(double s) {
  const long long total = std::llround(s);
  if (total < 60) return std::to_string(total) + " s";
  return std::to_string(total / 60) + " min " + std::to_string(total % 60) + " s";
}

void WriteTables(const fs::path& dir, const std::vector<sweep::QosRow>& rows, const Json& meta) {
  core::WriteFileAtomic(dir / "qos_sweep.csv", sweep::RenderCsv(sweep::QosTable(rows)));
  core::WriteFileAtomic(dir / "qos_sweep.jsonl", sweep::QosJsonLines(rows));
  sweep::Report report;
  sweep::Section section;
  section.title = "Transport variants";
  section.paragraphs.push_back(
      "One run per variant of the same experiment (" + meta["experiment"].get<std::string>() +
      ", budget " + std::to_string(meta["budget"].get<std::uint64_t>()) +
      "). Steps/s: joint steps per second of wall time (coordinator). RTT: the simulator's step "
      "round trip (observations out, the four actions in). Fallbacks: actions the simulator "
      "applied for a robot whose action was late or lost. World B/step: RTPS bytes of the world "
      "channel on the wire per step. Team B, discovery B: RTPS bytes per run. Rexmit: bytes "
      "the writers retransmitted (Cyclone's writer statistics).");
  section.tables.push_back(sweep::QosMarkdownTable(rows));
  report.sections.push_back(std::move(section));
  std::vector<std::pair<std::string, std::string>> figures;
  if (fs::exists(dir / "qos_sweep.png")) {
    figures.emplace_back("qos_sweep.png", "Steps/s, step RTT, wire bytes and task metrics");
  }
  core::WriteFileAtomic(dir / "qos_sweep.md",
                        sweep::RenderMarkdown(report, {"dcada qos-sweep"}, figures));
  core::WriteFileAtomic(dir / "qos_sweep.json", meta.dump(2) + "\n");
}

// the same experiment launched once per transport variant (with a capture unless
// --no-capture), one row per variant in DIR/qos_sweep.csv / .md / .jsonl and a figure
// (docs/WIRE.md). A variant whose run directory already holds this experiment's results is not
// run again. Returns 0 when every variant finished, 1 when one failed (the others still run),
// 128 + the signal when interrupted.
int RunQosSweep(const QosSweepOptions& opts, std::ostream& out) {
  if (opts.out.empty()) throw std::invalid_argument("--out: a sweep directory is required");
  const fs::path variants_file = VariantsFile(opts);
  const sweep::QosPlan plan = sweep::LoadQosPlan(variants_file);
  const std::vector<sweep::QosVariant> variants = sweep::SelectVariants(plan, opts.profiles);

  // every variant's experiment is resolved (and so checked) before anything runs
  LaunchOptions base = opts.launch;
  if (!base.run.budget) base.run.budget = plan.budget;
  // the base's transport fields are empty: each variant sets its own
  const config::Overrides overrides = LaunchOverrides(base);
  std::vector<config::Experiment> experiments;
  for (const sweep::QosVariant& v : variants) {
    try {
      experiments.push_back(
          config::LoadExperiment(base.run.experiment.ConfigPath(), v.Apply(overrides)));
    } catch (const config::ConfigError& e) {
      throw config::ConfigError("variant '" + v.name + "' of " + plan.source + ": " + e.what());
    }
  }
  const fs::path dir = opts.out;
  fs::create_directories(dir / "runs");
  if (base.capture) {
    try {
      wire::LiveCapture probe("lo", wire::DomainFilter(0), dir / ".capture_probe.pcap");
    } catch (const std::exception& e) {
      fs::remove(dir / ".capture_probe.pcap");
      throw std::runtime_error(std::string("qos-sweep: cannot capture on lo (") + e.what() +
                               "); run as root or with CAP_NET_RAW, or pass --no-capture");
    }
    fs::remove(dir / ".capture_probe.pcap");
    fs::remove(wire::CaptureStatsPath(dir / ".capture_probe.pcap"));
  }

  const config::Experiment& first = experiments.front();
  Json meta;
  meta["schema"] = "dcada.qos_sweep.v1";
  meta["command_line"] = opts.command_line;
  meta["variants_file"] = variants_file.string();
  meta["base"] = base.run.experiment.config_file;
  meta["experiment"] = std::string(sim::EnvName(first.env.kind)) + " " + first.level + " " +
                       std::string(config::MethodName(first.method.kind)) + " seed " +
                       std::to_string(first.seed);
  meta["budget"] = first.budget;
  meta["capture"] = base.capture;
  meta["variants"] = Json::array();
  for (const sweep::QosVariant& v : variants) meta["variants"].push_back(v.name);
  meta["status"] = "running";

  std::vector<sweep::QosRow> rows;
  int failed = 0;
  int interrupted = 0;
  double run_seconds = 0;
  int runs_here = 0;
  for (std::size_t i = 0; i < variants.size(); ++i) {
    const sweep::QosVariant& v = variants[i];
    const config::Experiment& exp = experiments[i];
    const fs::path run_dir = dir / "runs" / v.name;
    const std::string tag =
        "[" + std::to_string(i + 1) + "/" + std::to_string(variants.size()) + "] " + v.name;
    if (Finished(run_dir, config::ExperimentToText(exp), base.capture,
                 v.security.value_or(base.security))) {
      spdlog::info("qos-sweep: {}: already finished in {}; kept", tag, run_dir.string());
    } else {
      LaunchOptions launch = base;
      launch.run.out = run_dir.string();
      launch.run.overwrite = true;  // a failed or changed variant's earlier attempt
      launch.transport = exp.transport.profile;
      launch.world_qos = exp.transport.world.name;
      launch.team_qos = exp.transport.team.name;
      launch.logger_qos = exp.transport.logger.name;
      launch.action_timeout_ms = exp.transport.action_timeout_ms;
      if (v.security) launch.security = *v.security;
      spdlog::info("qos-sweep: {}: {} ({})", tag, v.description, run_dir.string());
      const auto start = Clock::now();
      std::ostringstream summary_line;
      const int rc = RunLaunch(launch, summary_line);
      const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
      run_seconds += seconds;
      ++runs_here;
      if (rc >= 128) {
        interrupted = rc;
      } else if (!opts.keep_pcap) {
        fs::remove(run_dir / "capture.pcap");
      }
      const std::size_t left = variants.size() - i - 1;
      // lossy variants run far slower than clean ones: the ETA is at the mean so far
      spdlog::info("qos-sweep: {}: {} in {}; {} left, ETA {} (at the mean so far)", tag,
                   rc == 0 ? "ok" : "failed", Duration(seconds), left,
                   Duration(run_seconds / runs_here * static_cast<double>(left)));
    }
    sweep::QosRow row = sweep::ReadQosRow(run_dir);
    row.variant = v.name;
    row.description = v.description;
    row.transport = exp.transport.profile;
    row.world_qos = exp.transport.world.name;
    row.action_timeout_ms = exp.transport.action_timeout_ms;
    if (!row.ok) ++failed;
    rows.push_back(std::move(row));
    if (interrupted) break;
    WriteTables(dir, rows, meta);
  }
  meta["status"] = interrupted ? "interrupted" : failed > 0 ? "failed" : "complete";
  WriteTables(dir, rows, meta);
  fs::remove(dir / "qos_sweep.png");  // an earlier invocation's figure is not this table's
  if (opts.plots && !interrupted) {
    RunPlotScript(
        "qos-sweep", "qos_sweep.py",
        {"--csv", (dir / "qos_sweep.csv").string(), "--out", (dir / "qos_sweep.png").string()},
        opts.python);
    WriteTables(dir, rows, meta);  // with the figure linked
  }
  out << Json{{"variants", rows.size()},
              {"failed", failed},
              {"status", meta["status"]},
              {"table", (dir / "qos_sweep.md").string()}}
             .dump()
      << "\n";
  spdlog::info("qos-sweep: {}: {} variants, {} failed; {}", meta["status"].get<std::string>(),
               rows.size(), failed, (dir / "qos_sweep.md").string());
  if (interrupted) return interrupted;
  return failed > 0 ? 1 : 0;
}

}  // namespace

Subcommand RegisterQosSweep(CLI::App& app) {
  auto opts = std::make_shared<QosSweepOptions>();
  CLI::App* cmd = app.add_subcommand(
      "qos-sweep",
      "launch the same experiment under several transport variants (reliable vs best effort, "
      "keep-last depth, packet loss) and tabulate steps/s, step RTT, wire bytes, retransmits, "
      "fallbacks and the task metrics");
  LaunchOptions& l = opts->launch;
  l.capture = true;  // the wire bytes are half of the table
  AddRunFlags(*cmd, &l.run, "--base");
  cmd->get_option("--base")->description(
      "the experiment every variant runs (protobuf text; default: the embedded default "
      "experiment); the flags below override it");
  cmd->get_option("--budget")
      ->description("joint environment steps per run (default: the variants file's budget)");
  cmd->add_option("--profiles", opts->profiles,
                  "comma-separated variants of the variants file, run in this order (default: "
                  "all of them)");
  cmd->add_option(
         "--variants", opts->variants,
         std::string("variants file (dcada.schema.QosSweepPlan; default ") + kDefaultVariants + ")")
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", opts->out, "sweep directory: runs/<variant>/ and the qos_sweep tables")
      ->required();
  cmd->add_flag("!--no-capture", l.capture,
                "run without a capture (no root or CAP_NET_RAW): no wire bytes in the table");
  cmd->add_flag("--keep-pcap", opts->keep_pcap,
                "keep each run's capture.pcap (default: removed once wire.json is written)");
  cmd->add_option("--timeout", l.timeout_s,
                  "stop a variant's run after this many seconds (0: none)")
      ->check(NonNegative());
  cmd->add_option("--bin-dir", l.bin_dir, "directory of the DDS executables (as for launch)")
      ->check(CLI::ExistingDirectory);
  cmd->add_flag("!--no-plots", opts->plots, "write the tables only");
  cmd->add_option("--python", opts->python,
                  "python3 with matplotlib for the figure (default: /usr/bin/python3)");
  cmd->footer(
      "Each variant (configs/transport/qos_sweep.pbtxt) sets some of the transport fields: the "
      "Cyclone DDS profile (loopback, lossy_1/5/20), the QoS profile per channel and the "
      "action timeout. Re-running resumes: a variant with this experiment's results is kept. "
      "See docs/WIRE.md.");
  return Bind(cmd, opts, &RunQosSweep);
}

}  // namespace dcada::cli
