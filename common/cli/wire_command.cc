#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <memory>
#include <ostream>
#include <stdexcept>

#include "common/cli/commands.h"
#include "common/cli/subcommand.h"
#include "common/core/atomic_file.h"
#include "common/wire/analysis.h"
#include "common/wire/report.h"

namespace dcada::cli {

int RunWire(const WireOptions& opts, std::ostream& out) {
  namespace fs = std::filesystem;
  const fs::path dir = opts.run_dir;
  const fs::path pcap = opts.pcap.empty() ? dir / "capture.pcap" : fs::path(opts.pcap);
  if (!fs::exists(pcap)) {
    throw std::runtime_error(pcap.string().append(": no capture (run dcada launch --capture)"));
  }
  const wire::WireResult result = wire::AnalyzeCaptureFile(pcap);
  const wire::RunCounts counts = wire::ReadRunCounts(dir);
  const auto json = wire::WireJson(result, counts);
  core::WriteFileAtomic(dir / "wire.json", json.dump(2).append("\n"));
  core::WriteFileAtomic(dir / "wire.md", wire::WireMarkdown(result, counts));
  if (result.endpoints_mapped == 0) {
    spdlog::warn("{}: no SEDP endpoint announcements: user traffic is unmapped", pcap.string());
  }
  out << json["team"].dump() << "\n";
  spdlog::info("wire: {} datagrams, {} UDP bytes; wrote {} and {}", result.datagrams,
               result.udp_bytes, (dir / "wire.json").string(), (dir / "wire.md").string());
  return 0;
}

Subcommand RegisterWire(CLI::App& app) {
  auto opts = std::make_shared<WireOptions>();
  CLI::App* cmd = app.add_subcommand(
      "wire", "attribute a run's captured RTPS traffic to channels and kinds: wire.json, wire.md");
  cmd->add_option("run_dir", opts->run_dir, "run directory")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--pcap", opts->pcap, "capture file (default: RUN_DIR/capture.pcap)");
  return Bind(cmd, opts, &RunWire);
}

}  // namespace dcada::cli
