// The per-second series of wire.json and wire_timeseries.csv (docs/WIRE.md §Time series).
#include <sstream>

#include "common/wire/report.h"

namespace dcada::wire {
namespace {

nlohmann::ordered_json Column(const Series& s, std::uint64_t SeriesBin::*field) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (const SeriesBin& b : s) a.push_back(b.*field);
  return a;
}

}  // namespace

nlohmann::ordered_json TimeseriesJson(const WireResult& r) {
  nlohmann::ordered_json channels = nlohmann::ordered_json::object();
  for (std::size_t c = 0; c < kChannelCount; ++c) {
    const Series& s = r.channel_series[c];
    channels[std::string(ChannelName(static_cast<Channel>(c)))] = {
        {"packets", Column(s, &SeriesBin::packets)},
        {"rtps_bytes", Column(s, &SeriesBin::rtps_bytes)},
        {"samples", Column(s, &SeriesBin::samples)}};
  }
  nlohmann::ordered_json topics = nlohmann::ordered_json::object();
  for (const auto& [name, s] : r.topic_series) {
    topics[name] = {{"rtps_bytes", Column(s, &SeriesBin::rtps_bytes)},
                    {"samples", Column(s, &SeriesBin::samples)}};
  }
  return {{"bin_s", 1},
          {"start_unix_s", r.first_time_s},
          {"seconds", r.channel_series.front().size()},
          {"channels", channels},
          {"topics", topics}};
}

std::string TimeseriesCsv(const WireResult& r) {
  std::ostringstream csv;
  csv << "second,scope,name,packets,rtps_bytes,samples\n";
  const std::size_t seconds = r.channel_series.front().size();
  for (std::size_t i = 0; i < seconds; ++i) {
    for (std::size_t c = 0; c < kChannelCount; ++c) {
      const SeriesBin& b = r.channel_series[c][i];
      csv << i << ",channel," << ChannelName(static_cast<Channel>(c)) << ',' << b.packets << ','
          << b.rtps_bytes << ',' << b.samples << '\n';
    }
    for (const auto& [name, s] : r.topic_series) {
      csv << i << ",topic," << name << ",," << s[i].rtps_bytes << ',' << s[i].samples << '\n';
    }
  }
  return csv.str();
}

}  // namespace dcada::wire
