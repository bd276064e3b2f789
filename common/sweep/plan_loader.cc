// reads and validates sweep plans; the only file of the sweep module that sees the protobuf
// schema. Errors go through config's locator, so they read like every other config error.
#include <google/protobuf/text_format.h>

#include <algorithm>

#include "common/config/config_error.h"
#include "common/config/internal/checker.h"
#include "common/config/internal/locator.h"
#include "common/config/internal/text_source.h"
#include "common/config/tables.h"
#include "common/schema/sweep_plan.pb.h"
#include "common/sweep/plan.h"

namespace dcada::sweep {
namespace {

namespace pb = google::protobuf;
using config::internal::Checker;
using config::internal::JoinNames;
using config::internal::Presence;

constexpr std::uint64_t kMaxBudget = 1'000'000'000'000ULL;  // as for experiments

// a product block with the parse locations of its fields
struct Block {
  Checker check;
  const pb::TextFormat::ParseInfoTree* tree = nullptr;  // null when unknown
};

// fails at element j of a repeated field: at the element's own line when the file wrote the
// values one per line, else at the field (a [a, b] list records one location for all of them)
[[noreturn]] void FailElement(const Block& b, std::string_view field, int j,
                              std::string_view problem) {
  const pb::FieldDescriptor* fd =
      b.check.message().GetDescriptor()->FindFieldByName(std::string(field));
  const int size = b.check.Size(field);
  int located = 0;
  while (b.tree != nullptr && located < size && b.tree->GetLocation(fd, located).line >= 0) {
    ++located;
  }
  if (size > 1 && located == size) b.check.FailAt(field, j, problem);
  b.check.Fail(field, problem);
}

int ListSize(const Block& b, std::string_view field, Presence presence) {
  const int n = b.check.Size(field);
  if (n == 0 && presence == Presence::kRequired) {
    b.check.Fail(field, "required field is missing; list at least one value");
  }
  return n;
}

// a list of names, each one of allowed and none twice
std::vector<std::string> Names(const Block& b, std::string_view field,
                               const std::vector<std::string>& allowed, Presence presence) {
  const pb::Message& m = b.check.message();
  const pb::FieldDescriptor* fd = m.GetDescriptor()->FindFieldByName(std::string(field));
  std::vector<std::string> names;
  const int n = ListSize(b, field, presence);
  for (int j = 0; j < n; ++j) {
    std::string v = m.GetReflection()->GetRepeatedString(m, fd, j);
    if (std::find(allowed.begin(), allowed.end(), v) == allowed.end()) {
      FailElement(b, field, j, "unknown value '" + v + "'; allowed: " + JoinNames(allowed));
    }
    if (std::find(names.begin(), names.end(), v) != names.end()) {
      FailElement(b, field, j, "duplicate value '" + v + "'");
    }
    names.push_back(std::move(v));
  }
  return names;
}

std::vector<std::uint64_t> Seeds(const Block& b) {
  const auto& p = static_cast<const schema::SweepProduct&>(b.check.message());
  std::vector<std::uint64_t> seeds;
  const int n = ListSize(b, "seed", Presence::kRequired);
  for (int j = 0; j < n; ++j) {
    const std::uint64_t s = p.seed(j);
    if (std::find(seeds.begin(), seeds.end(), s) != seeds.end()) {
      FailElement(b, "seed", j, "duplicate value " + std::to_string(s));
    }
    seeds.push_back(s);
  }
  return seeds;
}

Product ToProduct(const Block& b) {
  Product p;
  p.envs = Names(b, "env", config::EnvNames(), Presence::kRequired);
  p.levels = Names(b, "level", config::LevelNames(), Presence::kRequired);
  p.methods = Names(b, "method", config::MethodNames(), Presence::kRequired);
  if (b.check.Has("ablation")) {
    p.ablations = Names(b, "ablation", config::AblationNames(), Presence::kOptional);
  }
  if (b.check.Has("stress")) {
    p.stresses = Names(b, "stress", config::StressNames(), Presence::kOptional);
  }
  p.seeds = Seeds(b);
  // every ablation must apply to every method of the block
  for (std::size_t j = 0; j < p.ablations.size(); ++j) {
    for (const std::string& method : p.methods) {
      try {
        config::LoadMethod(method, p.ablations[j]);
      } catch (const config::ConfigError& e) {
        std::string problem = e.what();
        problem.append("; list that method in a product of its own");
        FailElement(b, "ablation", static_cast<int>(j), problem);
      }
    }
  }
  return p;
}

}  // namespace

Plan LoadPlanText(std::string_view text, std::string_view source,
                  const std::filesystem::path& base_dir) {
  const auto parsed = config::internal::ParseTextAs<schema::SweepPlan>(text, std::string(source));
  const config::internal::Locator locator(
      {parsed.source, &parsed.message, parsed.tree.get(), "", false});
  const Checker check(locator, parsed.message);

  Plan plan;
  plan.source = parsed.source;
  plan.text = std::string(text);
  plan.name = check.String("name", Presence::kOptional);
  plan.description = check.String("description", Presence::kOptional);
  if (check.Has("budget")) plan.budget = check.UInt("budget", 1, kMaxBudget);
  if (check.Has("world")) plan.world = check.OneOf("world", config::WorldNames());
  if (check.Has("config")) {
    const std::string config = check.String("config");
    if (config.empty()) check.Fail("config", "must not be empty");
    const std::filesystem::path path(config);
    plan.config = path.is_absolute() ? path : base_dir / path;
  }
  const int products = check.Size("product");
  if (products == 0) check.Fail("product", "no product block; a plan lists at least one");
  const pb::FieldDescriptor* product_fd =
      parsed.message.GetDescriptor()->FindFieldByName("product");
  for (int i = 0; i < products; ++i) {
    const Block block{check.Child("product", i), parsed.tree->GetTreeForNested(product_fd, i)};
    plan.products.push_back(ToProduct(block));
  }
  return plan;
}

Plan LoadPlan(const std::filesystem::path& file) {
  return LoadPlanText(config::internal::ReadTextFile(file), file.string(), file.parent_path());
}

}  // namespace dcada::sweep
