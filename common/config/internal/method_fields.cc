#include "common/config/internal/method_fields.h"

#include <map>
#include <optional>
#include <stdexcept>

namespace dcada::config::internal {
namespace {

MethodField IntField(std::string_view name, int MethodParams::*member, IntRange range) {
  MethodField f;
  f.name = name;
  f.type = FieldType::kInt;
  f.int_member = member;
  f.int_range = range;
  return f;
}

MethodField RealField(std::string_view name, double MethodParams::*member, RealRange range) {
  MethodField f;
  f.name = name;
  f.type = FieldType::kReal;
  f.real_member = member;
  f.real_range = range;
  return f;
}

MethodField BoolField(std::string_view name, bool MethodParams::*member) {
  MethodField f;
  f.name = name;
  f.type = FieldType::kBool;
  f.bool_member = member;
  return f;
}

}  // namespace

const std::vector<MethodField>& MethodFields() {
  using P = MethodParams;
  static const std::vector<MethodField> fields = {
      IntField("update_interval", &P::update_interval, {1, 1000}),
      IntField("candidates", &P::candidates, {1, 1024}),
      RealField("sigma", &P::sigma, RealRange::LeftOpen(0.0, 10.0)),
      RealField("alpha", &P::alpha, RealRange::LeftOpen(0.0, 100.0)),
      RealField("short_rollout_fraction", &P::short_rollout_fraction,
                RealRange::LeftOpen(0.0, 1.0)),
      RealField("accept_margin", &P::accept_margin, RealRange::Closed(-1e9, 1e9)),
      BoolField("crn", &P::crn),
      BoolField("always_accept", &P::always_accept),
      IntField("eval_seeds", &P::eval_seeds, {1, 64}),
      BoolField("normalize_obs", &P::normalize_obs),
      RealField("learning_rate", &P::learning_rate, RealRange::LeftOpen(0.0, 1.0)),
      RealField("gamma", &P::gamma, RealRange::Closed(0.0, 1.0)),
      RealField("entropy_coef", &P::entropy_coef, RealRange::Closed(0.0, 10.0)),
      RealField("grad_clip", &P::grad_clip, RealRange::LeftOpen(0.0, 1e6)),
      IntField("grad_steps_per_episode", &P::grad_steps_per_episode, {1, 1000}),
  };
  return fields;
}

const std::vector<std::string>& KnownMethods() {
  static const std::vector<std::string> names(kMethodNames.begin(), kMethodNames.end());
  return names;
}

const std::vector<std::string_view>& UsedFields(Method method) {
  // what each method's code reads (docs/METHODS.md §Hyperparameters)
  static const std::map<Method, std::vector<std::string_view>> used = {
      {Method::kDcada,
       {"update_interval", "candidates", "sigma", "alpha", "short_rollout_fraction",
        "accept_margin", "crn", "always_accept", "eval_seeds"}},
      {Method::kRandomPerturb, {"update_interval", "sigma", "crn"}},
      {Method::kObsNorm, {"normalize_obs"}},
      {Method::kLocalFt,
       {"update_interval", "short_rollout_fraction", "crn", "normalize_obs", "learning_rate",
        "gamma", "entropy_coef", "grad_clip", "grad_steps_per_episode"}},
      {Method::kShared, {}},
  };
  const auto it = used.find(method);
  if (it == used.end()) {
    throw std::logic_error("config: unknown method " + std::to_string(static_cast<int>(method)));
  }
  return it->second;
}

Method CheckedMethod(std::string_view name) {
  const std::optional<Method> m = ParseMethod(name);
  if (!m) throw std::logic_error("config: unknown method " + std::string(name));
  return *m;
}

}  // namespace dcada::config::internal
