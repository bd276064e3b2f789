// dcada_wire_capture DOMAIN OUT.pcap [IFACE [out|inout]]: records the RTPS destination ports of
// one DDS domain on IFACE (default lo; direction default: out except on lo) until SIGINT or
// SIGTERM, with its statistics in OUT.json (how tests/wire/fixtures/small_run.pcap was made;
// needs root or CAP_NET_RAW).
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <iostream>
#include <string>
#include <thread>

#include "common/wire/live_capture.h"

namespace {
std::atomic<bool> g_stop{false};
extern "C" void OnSignal(int /*sig*/) { g_stop.store(true); }
}  // namespace

int main(int argc, char** argv) {
  if (argc < 3 || argc > 5) {
    std::cerr << "usage: dcada_wire_capture DOMAIN OUT.pcap [IFACE [out|inout]]\n";
    return 2;
  }
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  try {
    const std::string filter = dcada::wire::DomainFilter(std::atoi(argv[1]));
    const std::string iface = argc >= 4 ? argv[3] : "lo";
    dcada::wire::CaptureOptions options;
    if (argc == 5) options.outgoing_only = std::string(argv[4]) == "out";
    dcada::wire::LiveCapture capture(iface, filter, argv[2], options);
    std::cerr << "capturing '" << filter << "' on " << iface << " into " << argv[2] << "\n";
    while (!g_stop.load()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    const auto stats = capture.Stop();
    std::cerr << stats.frames << " frames, " << stats.ps_drop << " dropped\n";
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
