#include "common/wire/aggregate.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <numeric>
#include <sstream>
#include <stdexcept>

namespace dcada::wire {
namespace {

using nlohmann::ordered_json;

// t(0.975, df) for df = 1..30; beyond, the normal quantile is within 2 %
constexpr std::array<double, 30> kT975 = {12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306,
                                          2.262,  2.228, 2.201, 2.179, 2.160, 2.145, 2.131, 2.120,
                                          2.110,  2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064,
                                          2.060,  2.056, 2.052, 2.048, 2.045, 2.042};

constexpr std::array<const char*, 3> kFigures = {"packets", "udp_bytes", "rtps_bytes"};

std::string Num(const ordered_json& v) {
  if (v.is_null()) return "-";
  std::ostringstream s;
  s << std::fixed << std::setprecision(v.get<double>() >= 100 ? 0 : 2) << v.get<double>();
  return s.str();
}

}  // namespace

double StudentT975(std::size_t df) {
  if (df == 0) throw std::invalid_argument("StudentT975: df must be at least 1");
  return df <= kT975.size() ? kT975[df - 1] : 1.96;
}

ordered_json Describe(const std::vector<double>& values) {
  const std::size_t n = values.size();
  ordered_json j = {{"n", n}};
  if (n == 0) return j;
  const double mean = std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(n);
  j["mean"] = mean;
  ordered_json sd, low, high;
  if (n >= 2) {
    double ss = 0;
    for (const double v : values) ss += (v - mean) * (v - mean);
    const double s = std::sqrt(ss / static_cast<double>(n - 1));
    const double half = StudentT975(n - 1) * s / std::sqrt(static_cast<double>(n));
    sd = s;
    low = mean - half;
    high = mean + half;
  }
  j["sd"] = sd;
  j["min"] = *std::min_element(values.begin(), values.end());
  j["max"] = *std::max_element(values.begin(), values.end());
  j["ci95"] = {low, high};
  return j;
}

ordered_json AggregateWire(const std::vector<std::filesystem::path>& runs) {
  std::vector<nlohmann::json> wires;
  for (const auto& dir : runs) {
    const auto path = dir / "wire.json";
    std::ifstream in(path);
    if (!in) throw std::runtime_error(path.string() + ": missing (run dcada wire first)");
    try {
      wires.push_back(nlohmann::json::parse(in));
    } catch (const nlohmann::json::exception& e) {
      throw std::runtime_error(path.string() + ": " + e.what());
    }
    if (!wires.back().value("valid", true)) {
      throw std::runtime_error(path.string() +
                               ": an invalid capture (invalid_reasons) is no "
                               "sample of the run's traffic");
    }
  }
  ordered_json channels = ordered_json::object();
  if (!wires.empty()) {
    for (const auto& [channel, entry] : wires.front()["channels"].items()) {
      ordered_json figures = ordered_json::object();
      for (const char* figure : kFigures) {
        std::vector<double> values;
        for (std::size_t i = 0; i < wires.size(); ++i) {
          const auto& c = wires[i]["channels"];
          if (!c.contains(channel)) {
            throw std::runtime_error((runs[i] / "wire.json").string() + ": no channel " + channel);
          }
          values.push_back(c[channel]["total"][figure].get<double>());
        }
        figures[figure] = Describe(values);
      }
      channels[channel] = figures;
    }
  }
  std::vector<double> team_samples;
  team_samples.reserve(wires.size());
  for (const auto& w : wires) team_samples.push_back(w["team"]["samples_on_wire"].get<double>());
  ordered_json run_list = ordered_json::array();
  for (const auto& r : runs) run_list.push_back(r.string());
  return {{"schema", "dcada.wire_aggregate.v1"},
          {"runs", run_list},
          {"channels", channels},
          {"team_samples_on_wire", Describe(team_samples)}};
}

std::string AggregateMarkdown(const ordered_json& a) {
  std::ostringstream md;
  md << "| channel | figure | n | mean | sd | sd / mean | min | max | 95 % CI of the mean |\n"
     << "| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | --- |\n";
  for (const auto& [channel, figures] : a["channels"].items()) {
    for (const auto& [figure, d] : figures.items()) {
      if (d.value("max", 0.0) == 0.0) continue;
      const bool has_sd = d.contains("sd") && !d["sd"].is_null();
      std::string rel = "-";
      if (has_sd && d["mean"].get<double>() != 0) {
        std::ostringstream p;
        p << std::fixed << std::setprecision(1)
          << 100 * d["sd"].get<double>() / d["mean"].get<double>() << " %";
        rel = p.str();
      }
      md << "| " << channel << " | " << figure << " | " << d["n"].get<std::size_t>() << " | "
         << Num(d["mean"]) << " | " << Num(has_sd ? d["sd"] : ordered_json()) << " | " << rel
         << " | " << Num(d["min"]) << " | " << Num(d["max"]) << " | "
         << (has_sd ? Num(d["ci95"][0]) + " - " + Num(d["ci95"][1]) : "-") << " |\n";
    }
  }
  return md.str();
}

}  // namespace dcada::wire
