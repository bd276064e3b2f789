#pragma once
// A live capture with libpcap into a pcap file, on its own thread (needs root or CAP_NET_RAW).

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>

namespace dcada::wire {

/// The BPF filter of one DDS domain's RTPS port range: `udp portrange A-B`, A = 7400 + 250 d,
/// B = A + 249.
std::string DomainFilter(int domain);

/// Records `interface` into `path` from construction until Stop() (or destruction).
class LiveCapture {
 public:
  /// Opens the interface, compiles and sets `filter` and opens the output file; throws
  /// std::runtime_error with libpcap's message (e.g. a missing permission) before any thread
  /// starts.
  LiveCapture(const std::string& interface, const std::string& filter,
              const std::filesystem::path& path);
  ~LiveCapture();
  LiveCapture(const LiveCapture&) = delete;
  LiveCapture& operator=(const LiveCapture&) = delete;

  /// Stops the thread, flushes and closes the file; returns the frames written.
  std::uint64_t Stop();

 private:
  struct Handles;
  std::unique_ptr<Handles> handles_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> frames_{0};
  std::thread thread_;
};

}  // namespace dcada::wire
