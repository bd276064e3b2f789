#include "common/dds/stop_signal.h"

#include <pthread.h>

#include <algorithm>
#include <mutex>
#include <stdexcept>
#include <vector>

namespace dcada::dds {
namespace {

std::mutex g_mu;
std::vector<dds_entity_t> g_guards;  // under g_mu
std::atomic<int> g_received{0};
std::atomic<bool> g_alive{false};

void TriggerAll(int signal) {
  const std::lock_guard<std::mutex> lock(g_mu);
  int none = 0;
  g_received.compare_exchange_strong(none, signal);
  for (const dds_entity_t guard : g_guards) dds_set_guardcondition(guard, true);
}

}  // namespace

StopSignal::StopSignal() {
  if (g_alive.exchange(true)) throw std::logic_error("StopSignal: one instance at a time");
  g_received.store(0);
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &set, &old_mask_);
  thread_ = std::thread([this, set] { Take(set); });
}

StopSignal::~StopSignal() {
  closing_.store(true);
  // SIGTERM is blocked in every thread and the signal thread takes it with sigwait, so it only
  // wakes that thread up; nothing terminates (the check below does not know sigwait)
  pthread_kill(thread_.native_handle(), SIGTERM);  // NOLINT(bugprone-bad-signal-to-kill-thread)
  thread_.join();
  pthread_sigmask(SIG_SETMASK, &old_mask_, nullptr);
  g_alive.store(false);
}

void StopSignal::Take(sigset_t set) {
  for (;;) {
    int signal = 0;
    if (sigwait(&set, &signal) != 0) continue;
    if (closing_.load()) return;
    TriggerAll(signal);
  }
}

std::string StopSignalName(int signal) {
  if (signal == SIGINT) return "SIGINT";
  if (signal == SIGTERM) return "SIGTERM";
  return "a stop request";
}

int StopSignal::Received() { return g_received.load(); }

void StopSignal::Attach(dds_entity_t guard) {
  const std::lock_guard<std::mutex> lock(g_mu);
  g_guards.push_back(guard);
  if (g_received.load() != 0) dds_set_guardcondition(guard, true);
}

void StopSignal::Detach(dds_entity_t guard) {
  const std::lock_guard<std::mutex> lock(g_mu);
  g_guards.erase(std::remove(g_guards.begin(), g_guards.end(), guard), g_guards.end());
}

}  // namespace dcada::dds
