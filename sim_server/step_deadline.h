#pragma once
// The simulator node's clock, without a clock: when a step's observations went out and when the
// last message came in, as time points given by the caller, and what is due at a given time
// point (the action timeout's fallback, the robot timeout, the stall timeout). Pure: the node
// passes steady_clock time points, the tests pass made-up ones.

#include <algorithm>
#include <chrono>
#include <cstdint>

namespace dcada::simserver {

class StepDeadline {
 public:
  using Clock = std::chrono::steady_clock;
  using TimePoint = Clock::time_point;
  using Duration = Clock::duration;

  struct Timeouts {
    /// a step's missing actions are replaced (SimServer::StepWithFallback); zero: never
    Duration action = Duration::zero();
    /// a step whose actions are still missing after this fails the run
    Duration robot = std::chrono::seconds(10);
    /// no message at all for this long while no rollout runs fails the run
    Duration stall = std::chrono::seconds(30);
    /// a step's observations go again to the robots whose actions are this late (and again
    /// after as long); zero: never
    Duration resend = Duration::zero();
  };

  enum class Due : std::uint8_t {
    kNothing,       ///< wait until Next()
    kFallback,      ///< step now with the fallback for the missing actions
    kRobotTimeout,  ///< a robot sent no action for the robot timeout: fail
    kStall,         ///< no rollout started for the stall timeout: fail
    kResend,        ///< send the late robots their observations again
  };

  StepDeadline(const Timeouts& timeouts, TimePoint now)
      : timeouts_(timeouts), step_sent_(now), last_message_(now), resent_(now) {}

  /// A new step's observations went out at `t`: its action and robot timeouts start.
  void StepSent(TimePoint t) {
    step_sent_ = t;
    resent_ = t;
  }
  /// The late robots' observations went again at `t`.
  void Resent(TimePoint t) { resent_ = t; }
  /// A message came in at `t`.
  void MessageReceived(TimePoint t) { last_message_ = t; }

  /// What is due at `now`; `active`: a rollout runs (the simulator waits for actions). The
  /// robot timeout wins over the fallback when both have passed.
  Due Check(bool active, TimePoint now) const {
    if (!active) return now - last_message_ > timeouts_.stall ? Due::kStall : Due::kNothing;
    if (now >= step_sent_ + timeouts_.robot) return Due::kRobotTimeout;
    if (has_fallback() && now >= step_sent_ + timeouts_.action) return Due::kFallback;
    if (has_resend() && now >= resent_ + timeouts_.resend) return Due::kResend;
    return Due::kNothing;
  }

  /// The earliest time point at which Check can return something else than kNothing (for the
  /// same `active`, and without new calls of StepSent or MessageReceived).
  TimePoint Next(bool active) const {
    if (!active) return last_message_ + timeouts_.stall + Duration(1);
    TimePoint next = step_sent_ + timeouts_.robot;
    if (has_fallback()) next = std::min(next, step_sent_ + timeouts_.action);
    if (has_resend()) next = std::min(next, resent_ + timeouts_.resend);
    return next;
  }

  TimePoint step_sent() const { return step_sent_; }
  bool has_fallback() const { return timeouts_.action > Duration::zero(); }
  bool has_resend() const { return timeouts_.resend > Duration::zero(); }

 private:
  Timeouts timeouts_;
  TimePoint step_sent_;
  TimePoint last_message_;
  TimePoint resent_;
};

}  // namespace dcada::simserver
