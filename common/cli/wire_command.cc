#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <memory>
#include <ostream>
#include <stdexcept>

#include "common/cli/commands.h"
#include "common/cli/subcommand.h"
#include "common/config/transport.h"
#include "common/core/atomic_file.h"
#include "common/wire/aggregate.h"
#include "common/wire/analysis.h"
#include "common/wire/endpoint_qos.h"
#include "common/wire/report.h"
#include "common/wire/validity.h"

namespace dcada::cli {
namespace {

namespace fs = std::filesystem;

// RUN_DIR/capture.pcap and RUN_DIR/capture-<interface>.pcap, sorted
std::vector<fs::path> RunCaptures(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (entry.path().extension() == ".pcap" &&
        (name == "capture.pcap" || name.rfind("capture-", 0) == 0)) {
      files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

// another host's processes' counts (its proc/) with RUN_DIR's; its summary has none
void AddHostCounts(const wire::RunCounts& host, wire::RunCounts* counts) {
  for (const auto& [name, n] : host.samples_written) counts->samples_written[name] += n;
  for (const auto& [topic, t] : host.topics) counts->topics[topic] += t;
}

// the reason why samples may be missing on the wire: the run's profile drops packets on
// purpose (the profile is read from the resolved experiment's transport block, by name only:
// the rest of the experiment, e.g. its checkpoint path, need not resolve here)
std::optional<std::string> TransportLossReason(const fs::path& dir) {
  const fs::path file = dir / "experiment.pbtxt";
  if (!fs::exists(file)) return std::nullopt;
  const std::string text = core::ReadFileBytes(file);
  const auto block = text.find("\ntransport {");
  const std::string key = "profile: \"";
  const auto at = block == std::string::npos ? block : text.find(key, block);
  if (at == std::string::npos) return std::nullopt;
  const auto end = text.find('"', at + key.size());
  const std::string profile = text.substr(at + key.size(), end - at - key.size());
  std::string_view xml;
  try {
    xml = config::TransportProfileXml(profile);
  } catch (const std::exception& e) {
    spdlog::info(
        "wire: {}: transport profile '{}' is not a shipped one ({}): missing samples "
        "count as unexplained",
        file.string(), profile, e.what());
    return std::nullopt;
  }
  const std::string_view tag = "<XmitLossiness>";
  const auto loss = xml.find(tag);
  if (loss == std::string_view::npos || xml.substr(loss + tag.size(), 2) == "0<") {
    return std::nullopt;
  }
  return "transport profile '" + profile +
         "' drops outgoing packets before they are sent (Internal/Test/XmitLossiness)";
}

int RunAggregate(const WireOptions& opts, std::ostream& out) {
  std::vector<fs::path> runs(opts.run_dirs.begin(), opts.run_dirs.end());
  const auto j = wire::AggregateWire(runs);
  const std::string md = wire::AggregateMarkdown(j);
  if (!opts.aggregate_out.empty()) {
    const fs::path path(opts.aggregate_out);
    core::WriteFileAtomic(path, j.dump(2).append("\n"));
    core::WriteFileAtomic(fs::path(path).replace_extension(".md"), md);
  }
  out << md;
  return 0;
}

}  // namespace

int RunWire(const WireOptions& opts, std::ostream& out) {
  if (opts.aggregate) return RunAggregate(opts, out);
  if (opts.run_dirs.size() != 1) {
    throw std::runtime_error("dcada wire: one RUN_DIR (several only with --aggregate)");
  }
  const fs::path dir = opts.run_dirs.front();
  std::vector<fs::path> pcaps(opts.pcaps.begin(), opts.pcaps.end());
  if (pcaps.empty()) {
    pcaps = RunCaptures(dir);
    for (const std::string& other : opts.host_dirs) {
      for (const fs::path& p : RunCaptures(other)) pcaps.push_back(p);
    }
  }
  if (pcaps.empty()) {
    throw std::runtime_error(
        (dir / "capture.pcap").string().append(": no capture (run dcada launch --capture)"));
  }
  for (const fs::path& p : pcaps) {
    if (!fs::exists(p)) throw std::runtime_error(p.string().append(": no such capture file"));
  }
  const wire::WireResult result = wire::AnalyzeCaptures(pcaps);
  wire::RunCounts counts = wire::ReadRunCounts(dir);
  for (const std::string& other : opts.host_dirs)
    AddHostCounts(wire::ReadRunCounts(other), &counts);
  wire::CaptureContext context = wire::ReadCaptureContext(result);
  context.loss_reason = TransportLossReason(dir);
  const wire::Validity validity = wire::Validate(result, counts, context);
  const auto json = wire::WireJson(result, counts, validity);
  core::WriteFileAtomic(dir / "wire.json", json.dump(2).append("\n"));
  core::WriteFileAtomic(dir / "wire.md", wire::WireMarkdown(result, counts));
  core::WriteFileAtomic(dir / "wire_timeseries.csv", wire::TimeseriesCsv(result));
  if (result.endpoints_mapped == 0) {
    spdlog::warn("{}: no SEDP endpoint announcements: user traffic is unmapped",
                 pcaps.front().string());
  }
  for (const std::string& w : validity.warnings) spdlog::info("wire: not checked: {}", w);
  if (result.fragments.fragments > 0) {
    spdlog::info("wire: {} IPv4 fragments: {} datagrams reassembled from {}, {} incomplete",
                 result.fragments.fragments, result.fragments.reassembled_datagrams,
                 result.fragments.reassembled_fragments, result.fragments.incomplete_datagrams);
  }
  if (opts.endpoints) out << wire::EndpointsText(result) << "\n";
  out << json["team"].dump() << "\n";
  spdlog::info(
      "wire: {} datagrams, {} UDP bytes from {} file(s); wrote {}, wire.md and "
      "wire_timeseries.csv",
      result.datagrams, result.udp_bytes, pcaps.size(), (dir / "wire.json").string());
  if (!validity.valid) {
    for (const std::string& r : validity.reasons) spdlog::error("wire: INVALID CAPTURE: {}", r);
    spdlog::error(
        "wire: {} is marked invalid (\"valid\": false): its counts are not the run's "
        "traffic",
        (dir / "wire.json").string());
    return kWireInvalidExit;
  }
  return 0;
}

Subcommand RegisterWire(CLI::App& app) {
  auto opts = std::make_shared<WireOptions>();
  CLI::App* cmd = app.add_subcommand(
      "wire",
      "attribute a run's captured RTPS traffic to channels and kinds: wire.json, wire.md, "
      "wire_timeseries.csv");
  cmd->add_option("run_dir", opts->run_dirs, "run directory (several with --aggregate)")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--pcap", opts->pcaps,
                  "capture file, repeatable: the captures of several interfaces or hosts are "
                  "merged (default: RUN_DIR/capture.pcap and RUN_DIR/capture-*.pcap)");
  cmd->add_option("--host-dir", opts->host_dirs,
                  "the run directory of a launch plan's other host, repeatable: its captures "
                  "(unless --pcap) and its processes' counts join RUN_DIR's")
      ->check(CLI::ExistingDirectory);
  cmd->add_flag("--endpoints", opts->endpoints,
                "also print every endpoint's QoS from discovery (like ros2 topic info -v)");
  cmd->add_flag("--aggregate", opts->aggregate,
                "describe the wire.json of several identical runs: per channel mean, sd, min, "
                "max and a 95 % t interval (Markdown on stdout)");
  cmd->add_option("--aggregate-out", opts->aggregate_out,
                  "with --aggregate: also write this JSON file and its .md beside it")
      ->needs("--aggregate");
  cmd->footer(
      "Exit status 0 when the capture is valid; 3 when wire.json was written but the capture "
      "is invalid (frames dropped by the kernel, incomplete IPv4 fragments, or samples the "
      "writers counted missing on the wire without a transport reason: wire.json "
      "invalid_reasons); 1 on an error; 2 on a usage error. See docs/WIRE.md.");
  return Bind(cmd, opts, &RunWire);
}

}  // namespace dcada::cli
