#include "common/sweep/progress.h"

#include <cmath>

namespace dcada::sweep {

double SweepStatus::StepsPerSecond() const {
  if (steps_done == 0 || elapsed_seconds <= 0.0) return 0.0;
  return static_cast<double>(steps_done) / elapsed_seconds;
}

double SweepStatus::EtaSeconds() const {
  if (steps_remaining == 0) return 0.0;
  const double rate = StepsPerSecond();
  return rate > 0.0 ? static_cast<double>(steps_remaining) / rate : -1.0;
}

std::string FormatDuration(double seconds) {
  if (seconds < 0.0 || !std::isfinite(seconds)) return "?";
  const auto s = static_cast<long long>(std::llround(seconds));
  const auto two = [](long long v) {
    std::string text = v < 10 ? "0" : "";
    return text.append(std::to_string(v));
  };
  if (s >= 3600) return std::to_string(s / 3600) + "h" + two(s / 60 % 60) + "m";
  if (s >= 60) return std::to_string(s / 60) + "m" + two(s % 60) + "s";
  return std::to_string(s) + "s";
}

std::string FormatStatus(const SweepStatus& st, const std::string& last) {
  std::string line = std::to_string(st.done());
  line.append("/").append(std::to_string(st.total)).append(" runs (");
  line.append(std::to_string(st.skipped)).append(" skipped");
  if (st.rerun > 0) line.append(", ").append(std::to_string(st.rerun)).append(" rerun");
  line.append("), ");
  line.append(std::to_string(st.running)).append(" running, elapsed ");
  line.append(FormatDuration(st.elapsed_seconds)).append(", ");
  line.append(std::to_string(std::llround(st.StepsPerSecond()))).append(" steps/s, ETA ");
  line.append(FormatDuration(st.EtaSeconds()));
  if (!last.empty()) line.append("; last: ").append(last);
  return line;
}

}  // namespace dcada::sweep
