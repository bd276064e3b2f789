#include "common/launch/supervise.h"

#include <cstdio>
#include <thread>

#include "common/launch/log_tail.h"

namespace dcada::launch {
namespace {

using Clock = std::chrono::steady_clock;

// "robot1, robot3"
std::string Names(const Supervisor& supervisor, const std::vector<std::size_t>& children) {
  std::string names;
  for (const std::size_t i : children) {
    if (!names.empty()) names.append(", ");
    names.append(supervisor.result(i).name);
  }
  return names.empty() ? std::string("none") : names;
}

std::string Seconds(std::chrono::milliseconds ms) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g s", static_cast<double>(ms.count()) / 1000.0);
  return buf;
}

}  // namespace

Outcome Supervise(Supervisor* supervisor, const SupervisePolicy& policy) {
  const Clock::time_point start = Clock::now();
  std::optional<Clock::time_point> drain_deadline;
  std::optional<Clock::time_point> settle_deadline;
  Outcome outcome;
  // every end but success: stop what still runs
  const auto stop = [&](Outcome::Kind kind) {
    outcome.kind = kind;
    const std::vector<std::size_t> stopped =
        supervisor->StopAll(policy.stop_grace, policy.poll_interval);
    if (kind != Outcome::Kind::kChildFailed) outcome.children = stopped;
    return outcome;
  };
  while (true) {
    for (const std::size_t i : supervisor->Poll()) {
      if (!supervisor->result(i).succeeded()) {
        outcome.children.push_back(i);
      } else if (i == policy.primary) {
        drain_deadline = Clock::now() + policy.drain_timeout;
      }
    }
    if (!outcome.children.empty()) {
      if (policy.end_at_once && policy.end_at_once(supervisor->result(outcome.children.front()))) {
        return stop(Outcome::Kind::kChildFailed);
      }
      if (!settle_deadline) settle_deadline = Clock::now() + policy.failure_settle;
      if (supervisor->running() == 0 || Clock::now() >= *settle_deadline) {
        return stop(Outcome::Kind::kChildFailed);
      }
      std::this_thread::sleep_for(policy.poll_interval);
      continue;
    }
    if (supervisor->running() == 0) return outcome;
    if (policy.stop_requested) {
      outcome.signal = policy.stop_requested();
      if (outcome.signal != 0) return stop(Outcome::Kind::kInterrupted);
    }
    const Clock::time_point now = Clock::now();
    if (drain_deadline && now >= *drain_deadline) return stop(Outcome::Kind::kLeftover);
    if (policy.timeout && now - start >= *policy.timeout) return stop(Outcome::Kind::kTimeout);
    std::this_thread::sleep_for(policy.poll_interval);
  }
}

std::string Explain(const Outcome& outcome, const Supervisor& supervisor,
                    const SupervisePolicy& policy) {
  std::string text;
  switch (outcome.kind) {
    case Outcome::Kind::kSuccess:
      return "all " + std::to_string(supervisor.size()) + " processes exited with status 0";
    case Outcome::Kind::kChildFailed:
      for (const std::size_t i : outcome.children) {
        const ChildResult& r = supervisor.result(i);
        const std::string line = LastErrorLine(supervisor.spec(i).log_path);
        if (!text.empty()) text.append("; ");
        text.append(r.name).append(" (pid ").append(std::to_string(r.pid)).append(") ");
        text.append(r.Describe());
        if (!line.empty()) text.append(": ").append(line);
        text.append(" [log ").append(supervisor.spec(i).log_path.string()).append("]");
      }
      return text.append("; the other processes were stopped");
    case Outcome::Kind::kLeftover:
      return supervisor.result(policy.primary).name + " finished, but " +
             Names(supervisor, outcome.children) + " had not exited " +
             Seconds(policy.drain_timeout) + " later and had to be stopped";
    case Outcome::Kind::kTimeout:
      return "the run did not finish within --timeout " +
             Seconds(policy.timeout.value_or(std::chrono::milliseconds{0})) + "; stopped " +
             Names(supervisor, outcome.children);
    case Outcome::Kind::kInterrupted:
      return "interrupted by " + SignalName(outcome.signal) + "; stopped " +
             Names(supervisor, outcome.children);
  }
  return text;
}

std::string OutcomeName(Outcome::Kind kind) {
  switch (kind) {
    case Outcome::Kind::kSuccess:
      return "success";
    case Outcome::Kind::kChildFailed:
      return "child_failed";
    case Outcome::Kind::kLeftover:
      return "leftover";
    case Outcome::Kind::kTimeout:
      return "timeout";
    case Outcome::Kind::kInterrupted:
      return "interrupted";
  }
  return "unknown";
}

}  // namespace dcada::launch
