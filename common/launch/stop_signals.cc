#include "common/launch/stop_signals.h"

#include <atomic>
#include <csignal>

namespace dcada::launch {
namespace {

std::atomic<int> g_received{0};
struct sigaction g_old_int {};
struct sigaction g_old_term {};

extern "C" void OnStopSignal(int signal) {
  int none = 0;
  g_received.compare_exchange_strong(none, signal);
}

}  // namespace

StopSignals::StopSignals() {
  g_received.store(0);
  struct sigaction action {};
  action.sa_handler = OnStopSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = static_cast<int>(SA_RESETHAND);  // the flag is 0x80000000
  sigaction(SIGINT, &action, &g_old_int);
  sigaction(SIGTERM, &action, &g_old_term);
}

StopSignals::~StopSignals() {
  sigaction(SIGINT, &g_old_int, nullptr);
  sigaction(SIGTERM, &g_old_term, nullptr);
}

int StopSignals::Received() { return g_received.load(); }

}  // namespace dcada::launch
