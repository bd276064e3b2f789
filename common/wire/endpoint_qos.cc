#include "common/wire/endpoint_qos.h"

#include <cstdio>
#include <sstream>
#include <vector>

namespace dcada::wire {
namespace {

using nlohmann::ordered_json;

// the DDS 1.4 defaults: a writer is reliable with 100 ms max blocking, a reader best effort
constexpr std::uint32_t kBestEffort = 1, kReliable = 2;
constexpr RtpsDuration kInfinite{0x7fffffff, 0xffffffffU};
constexpr RtpsDuration k100Ms{0, 429496730U};

template <typename T>
T Or(const std::optional<T>& v, T fallback, const char* name, std::vector<std::string>* defaults) {
  if (v) return *v;
  defaults->emplace_back(name);
  return fallback;
}

ordered_json Ms(const RtpsDuration& d) {
  if (d.Infinite()) return "infinite";
  return d.Millis();
}

std::string MsText(const RtpsDuration& d) {
  if (d.Infinite()) return "infinite";
  std::ostringstream s;
  s << d.Millis() << " ms";
  return s.str();
}

const char* DurabilityName(std::uint32_t k) {
  switch (k) {
    case 0:
      return "volatile";
    case 1:
      return "transient_local";
    case 2:
      return "transient";
    case 3:
      return "persistent";
    default:
      return "unknown";
  }
}

const char* LivelinessName(std::uint32_t k) {
  switch (k) {
    case 0:
      return "automatic";
    case 1:
      return "manual_by_participant";
    case 2:
      return "manual_by_topic";
    default:
      return "unknown";
  }
}

// the QoS with defaults applied
struct Resolved {
  std::uint32_t reliability;
  RtpsDuration max_blocking;
  std::uint32_t durability;
  std::uint32_t history;
  std::int32_t depth;
  RtpsDuration deadline;
  std::uint32_t liveliness;
  RtpsDuration lease;
  RtpsDuration latency_budget;
  std::uint32_t ownership;
  std::vector<std::string> from_default;
};

Resolved Resolve(const Endpoint& e) {
  const SedpQos& q = e.info.qos;
  Resolved r{};
  auto* d = &r.from_default;
  r.reliability = Or(q.reliability, e.writer ? kReliable : kBestEffort, "reliability", d);
  r.max_blocking = q.max_blocking.value_or(k100Ms);
  r.durability = Or(q.durability, 0U, "durability", d);
  r.history = Or(q.history, 0U, "history", d);
  r.depth = q.history_depth.value_or(1);
  r.deadline = Or(q.deadline, kInfinite, "deadline", d);
  r.liveliness = Or(q.liveliness, 0U, "liveliness", d);
  r.lease = q.lease.value_or(kInfinite);
  r.latency_budget = Or(q.latency_budget, RtpsDuration{}, "latency_budget", d);
  r.ownership = Or(q.ownership, 0U, "ownership", d);
  return r;
}

std::string HistoryText(const Resolved& r) {
  return r.history == 1 ? "keep_all" : "keep_last " + std::to_string(r.depth);
}

}  // namespace

std::string GuidText(const Guid& g) {
  std::string s;
  char buf[4];
  for (std::size_t i = 0; i < g.prefix.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%02x", g.prefix[i]);
    s.append(buf);
    if (i % 4 == 3) s.push_back('.');
  }
  char entity[9];
  std::snprintf(entity, sizeof entity, "%08x", g.entity);
  return s.append(entity);
}

ordered_json EndpointJson(const Endpoint& e) {
  const Resolved r = Resolve(e);
  const std::string guid = GuidText(e.info.guid);
  ordered_json j = {{"guid", guid},
                    {"participant", guid.substr(0, 26)},
                    {"topic", e.info.topic},
                    {"type", e.info.type},
                    {"kind", e.writer ? "writer" : "reader"},
                    {"channel", std::string(ChannelName(ChannelOfTopic(e.info.topic)))},
                    {"reliability", r.reliability == kReliable ? "reliable" : "best_effort"},
                    {"max_blocking_ms", Ms(r.max_blocking)},
                    {"durability", DurabilityName(r.durability)},
                    {"history", HistoryText(r)},
                    {"deadline_ms", Ms(r.deadline)},
                    {"liveliness", LivelinessName(r.liveliness)},
                    {"lease_ms", Ms(r.lease)},
                    {"latency_budget_ms", Ms(r.latency_budget)},
                    {"ownership", r.ownership == 1 ? "exclusive" : "shared"},
                    {"from_default", r.from_default}};
  return j;
}

std::string EndpointsText(const WireResult& res) {
  std::ostringstream out;
  std::string topic;
  for (const Endpoint& e : res.endpoints) {
    if (e.info.topic != topic) {
      topic = e.info.topic;
      std::size_t writers = 0, readers = 0;
      for (const Endpoint& x : res.endpoints) {
        if (x.info.topic == topic) ++(x.writer ? writers : readers);
      }
      out << (out.tellp() > 0 ? "\n" : "") << "Topic: " << topic << "\nType: " << e.info.type
          << "\nPublisher count: " << writers << "\nSubscription count: " << readers << "\n";
    }
    const Resolved r = Resolve(e);
    out << "\n  Endpoint type: " << (e.writer ? "PUBLISHER" : "SUBSCRIPTION")
        << "\n  GID: " << GuidText(e.info.guid) << "\n  QoS profile:"
        << "\n    Reliability: " << (r.reliability == kReliable ? "RELIABLE" : "BEST_EFFORT")
        << " (max blocking " << MsText(r.max_blocking) << ")"
        << "\n    History: " << HistoryText(r)
        << "\n    Durability: " << DurabilityName(r.durability)
        << "\n    Deadline: " << MsText(r.deadline)
        << "\n    Liveliness: " << LivelinessName(r.liveliness) << " (lease " << MsText(r.lease)
        << ")"
        << "\n    Latency budget: " << MsText(r.latency_budget)
        << "\n    Ownership: " << (r.ownership == 1 ? "exclusive" : "shared") << "\n";
    if (!r.from_default.empty()) {
      out << "    (not announced, the DDS default:";
      for (const std::string& n : r.from_default) out << ' ' << n;
      out << ")\n";
    }
  }
  return out.str();
}

}  // namespace dcada::wire
