#include <spdlog/spdlog.h>

#include <ostream>
#include <stdexcept>

#include "common/cli/commands.h"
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

}  // namespace dcada::cli
