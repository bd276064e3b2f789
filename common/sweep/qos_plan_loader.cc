// reads and validates the variants of `dcada qos-sweep`; errors read like every other config's
#include <algorithm>
#include <stdexcept>

#include "common/config/config_error.h"
#include "common/config/internal/checker.h"
#include "common/config/internal/locator.h"
#include "common/config/internal/text_source.h"
#include "common/config/transport.h"
#include "common/schema/sweep_plan.pb.h"
#include "common/sweep/qos_plan.h"

namespace dcada::sweep {
namespace {

using config::internal::Checker;
using config::internal::Presence;
using R = config::internal::RealRange;

constexpr std::uint64_t kMaxBudget = 1'000'000'000'000ULL;  // as for experiments

bool IsName(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
  });
}

QosVariant ToVariant(const Checker& c) {
  QosVariant v;
  v.name = c.String("name");
  if (!IsName(v.name)) c.Fail("name", "'" + v.name + "' is not a name; allowed: [a-z0-9_]+");
  v.description = c.String("description", Presence::kOptional);
  if (c.Has("transport")) v.transport = c.OneOf("transport", config::TransportProfileNames());
  const std::vector<std::string> qos = config::QosProfileNames();
  if (c.Has("world_qos")) v.world_qos = c.OneOf("world_qos", qos);
  if (c.Has("team_qos")) v.team_qos = c.OneOf("team_qos", qos);
  if (c.Has("logger_qos")) v.logger_qos = c.OneOf("logger_qos", qos);
  if (c.Has("action_timeout_ms")) {
    v.action_timeout_ms = c.Real("action_timeout_ms", R::Closed(0.0, 60000.0));
  }
  if (c.Has("security")) v.security = c.OneOf("security", {"off", "sign", "encrypt"});
  return v;
}

}  // namespace

config::Overrides QosVariant::Apply(config::Overrides base) const {
  if (transport) base.transport = transport;
  if (world_qos) base.world_qos = world_qos;
  if (team_qos) base.team_qos = team_qos;
  if (logger_qos) base.logger_qos = logger_qos;
  if (action_timeout_ms) base.action_timeout_ms = action_timeout_ms;
  return base;
}

QosPlan LoadQosPlanText(std::string_view text, std::string_view source) {
  const auto parsed =
      config::internal::ParseTextAs<schema::QosSweepPlan>(text, std::string(source));
  const config::internal::Locator locator(
      {parsed.source, &parsed.message, parsed.tree.get(), "", false});
  const Checker check(locator, parsed.message);
  QosPlan plan;
  plan.source = parsed.source;
  if (check.Has("budget")) plan.budget = check.UInt("budget", 1, kMaxBudget);
  const int n = check.Size("variant");
  if (n == 0) check.Fail("variant", "no variant block; list at least one");
  for (int i = 0; i < n; ++i) {
    const Checker child = check.Child("variant", i);
    QosVariant v = ToVariant(child);
    for (const QosVariant& other : plan.variants) {
      if (other.name == v.name) child.Fail("name", "duplicate name '" + v.name + "'");
    }
    plan.variants.push_back(std::move(v));
  }
  return plan;
}

QosPlan LoadQosPlan(const std::filesystem::path& file) {
  return LoadQosPlanText(config::internal::ReadTextFile(file), file.string());
}

std::vector<QosVariant> SelectVariants(const QosPlan& plan, std::string_view names) {
  if (names.empty()) return plan.variants;
  std::string all;
  for (const QosVariant& v : plan.variants) all.append(all.empty() ? "" : ", ").append(v.name);
  std::vector<QosVariant> chosen;
  std::size_t start = 0;
  while (start <= names.size()) {
    const std::size_t comma = std::min(names.find(',', start), names.size());
    const std::string name(names.substr(start, comma - start));
    start = comma + 1;
    const auto it = std::find_if(plan.variants.begin(), plan.variants.end(),
                                 [&](const QosVariant& v) { return v.name == name; });
    if (it == plan.variants.end()) {
      std::string message = "--profiles: unknown profile '";
      message.append(name).append("' in ").append(plan.source).append("; allowed: ").append(all);
      throw std::invalid_argument(message);
    }
    if (std::any_of(chosen.begin(), chosen.end(),
                    [&](const QosVariant& v) { return v.name == name; })) {
      throw std::invalid_argument("--profiles: '" + name + "' is listed twice");
    }
    chosen.push_back(*it);
  }
  return chosen;
}

}  // namespace dcada::sweep
