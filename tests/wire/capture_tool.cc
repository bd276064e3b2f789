// dcada_wire_capture DOMAIN OUT.pcap: records the RTPS port range of one DDS domain on "lo"
// until SIGINT or SIGTERM (how tests/wire/fixtures/small_run.pcap was made; needs root or
// CAP_NET_RAW).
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
  if (argc != 3) {
    std::cerr << "usage: dcada_wire_capture DOMAIN OUT.pcap\n";
    return 2;
  }
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  try {
    const std::string filter = dcada::wire::DomainFilter(std::atoi(argv[1]));
    dcada::wire::LiveCapture capture("lo", filter, argv[2]);
    std::cerr << "capturing '" << filter << "' into " << argv[2] << "\n";
    while (!g_stop.load()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    std::cerr << capture.Stop() << " frames\n";
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
