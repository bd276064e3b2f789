#pragma once
// A live capture with libpcap into a pcap file, on its own thread (needs root or CAP_NET_RAW),
// and the statistics of the capture itself (what the kernel dropped) in a JSON sidecar.

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace dcada::wire {

/// The BPF filter of one DDS domain's RTPS port range: `udp dst portrange A-B`, A = 7400 +
/// 250 d, B = A + 249, or a later IPv4 fragment of any UDP datagram (it has no port; the
/// reassembly keeps those whose first fragment matched). Destination ports only: a datagram
/// from a port of the range to a foreign port is not the domain's.
std::string DomainFilter(int domain);

struct CaptureOptions {
  /// the kernel's capture buffer (pcap_set_buffer_size): what absorbs a capture thread that
  /// falls behind; 32 MiB holds seconds of a run's traffic
  std::size_t buffer_bytes = std::size_t{32} << 20;
  /// test hook: the capture thread sleeps this long before it reads its first frame (a
  /// starved capture, to test that drops are detected)
  int stall_ms = 0;
  /// capture outgoing frames only (pcap_setdirection PCAP_D_OUT); nullopt: outgoing on every
  /// interface but loopback, where Linux shows each packet once, as incoming
  std::optional<bool> outgoing_only;
};

/// What one capture recorded and what libpcap says it lost (pcap_stats at Stop).
struct CaptureStats {
  std::string interface;
  std::string filter;
  std::string direction;  ///< "out" or "inout"
  std::uint64_t buffer_bytes = 0;
  std::uint64_t frames = 0;  ///< written to the file
  /// frames the kernel passed the filter, dropped ones included, before libpcap's own
  /// selection (on Linux both copies of a packet on lo, both directions with outgoing_only)
  std::uint64_t ps_recv = 0;
  std::uint64_t ps_drop = 0;    ///< dropped: no room in the buffer
  std::uint64_t ps_ifdrop = 0;  ///< dropped by the interface (0 where not supported)
  std::int64_t start_unix_ms = 0;
  std::int64_t stop_unix_ms = 0;
  nlohmann::ordered_json ToJson() const;
  /// throws std::runtime_error naming `where` on a missing or mistyped field
  static CaptureStats FromJson(const nlohmann::json& j, const std::string& where);
};

/// The sidecar of a capture file: X.pcap -> X.json.
std::filesystem::path CaptureStatsPath(const std::filesystem::path& pcap);
/// Reads a sidecar; nullopt when there is none (a capture made by another tool).
std::optional<CaptureStats> ReadCaptureStats(const std::filesystem::path& pcap);

/// Where `dcada launch --capture` writes each interface's capture in `dir`: lo alone (or no
/// interface) into capture.pcap, otherwise each into capture-<iface>.pcap. Throws
/// std::invalid_argument on a repeated or empty interface name.
std::vector<std::pair<std::string, std::filesystem::path>> CaptureFiles(
    const std::vector<std::string>& interfaces, const std::filesystem::path& dir);

/// Records `interface` into `path` from construction until Stop() (or destruction).
class LiveCapture {
 public:
  /// Opens the interface, compiles and sets `filter` and opens the output file; throws
  /// std::runtime_error with libpcap's message (e.g. a missing permission) before any thread
  /// starts.
  LiveCapture(const std::string& interface, const std::string& filter,
              const std::filesystem::path& path, const CaptureOptions& options = {});
  ~LiveCapture();
  LiveCapture(const LiveCapture&) = delete;
  LiveCapture& operator=(const LiveCapture&) = delete;

  /// Stops the thread, reads pcap_stats, flushes and closes the file and writes the sidecar
  /// (CaptureStatsPath) atomically; returns the statistics. Idempotent.
  CaptureStats Stop();

 private:
  struct Handles;
  std::unique_ptr<Handles> handles_;
  std::filesystem::path path_;
  CaptureStats stats_;
  int stall_ms_ = 0;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> frames_{0};
  std::thread thread_;
};

}  // namespace dcada::wire
