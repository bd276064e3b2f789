#include "common/config/internal/checker.h"

#include <google/protobuf/descriptor.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <stdexcept>

namespace dcada::config::internal {

bool RealRange::Contains(double v) const {
  const bool above = lo_open ? v > lo : v >= lo;
  const bool below = hi_open ? v < hi : v <= hi;
  return above && below;  // false for NaN
}

std::string RealRange::Text() const {
  return std::string(lo_open ? "(" : "[") + RealText(lo) + ", " + RealText(hi) +
         (hi_open ? ")" : "]");
}

std::string RealText(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  const auto result = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, result.ptr);
}

std::string JoinNames(const std::vector<std::string>& names) {
  std::string text;
  for (const std::string& name : names) {
    if (!text.empty()) text += ", ";
    text += name;
  }
  return text.empty() ? "(none)" : text;
}

Checker::Checker(const Locator& locator, const pb::Message& message, FieldPath base)
    : locator_(&locator), message_(&message), base_(std::move(base)) {}

const pb::FieldDescriptor* Checker::Field(std::string_view name) const {
  const pb::FieldDescriptor* field = message_->GetDescriptor()->FindFieldByName(std::string(name));
  if (field == nullptr) {
    throw std::logic_error("config: " + message_->GetTypeName() + " has no field " +
                           std::string(name));
  }
  return field;
}

bool Checker::Has(std::string_view field) const {
  const pb::FieldDescriptor* fd = Field(field);
  const pb::Reflection* refl = message_->GetReflection();
  return fd->is_repeated() ? refl->FieldSize(*message_, fd) > 0 : refl->HasField(*message_, fd);
}

int Checker::Size(std::string_view field) const {
  return message_->GetReflection()->FieldSize(*message_, Field(field));
}

Checker Checker::Child(std::string_view field, int index) const {
  const pb::FieldDescriptor* fd = Field(field);
  const pb::Reflection* refl = message_->GetReflection();
  FieldPath path = base_;
  path.push_back({fd, index});
  const pb::Message& child = fd->is_repeated() ? refl->GetRepeatedMessage(*message_, fd, index)
                                               : refl->GetMessage(*message_, fd);
  return Checker(*locator_, child, std::move(path));
}

bool Checker::Present(std::string_view field, Presence presence) const {
  if (Has(field)) return true;
  if (presence == Presence::kRequired) Fail(field, "required field is missing");
  return false;
}

double Checker::Real(std::string_view field, const RealRange& range, Presence presence) const {
  if (!Present(field, presence)) return 0.0;
  const double v = message_->GetReflection()->GetDouble(*message_, Field(field));
  if (!range.Contains(v)) Fail(field, RealText(v) + " is out of range; allowed " + range.Text());
  return v;
}

std::int64_t Checker::Int(std::string_view field, const IntRange& range, Presence presence) const {
  if (!Present(field, presence)) return 0;
  const std::int64_t v = message_->GetReflection()->GetInt32(*message_, Field(field));
  if (!range.Contains(v)) {
    Fail(field, std::to_string(v) + " is out of range; allowed " + range.Text());
  }
  return v;
}

std::int64_t Checker::IntIn(std::string_view field, const std::vector<std::int64_t>& allowed,
                            Presence presence) const {
  if (!Present(field, presence)) return 0;
  const std::int64_t v = message_->GetReflection()->GetInt32(*message_, Field(field));
  if (std::find(allowed.begin(), allowed.end(), v) == allowed.end()) {
    std::vector<std::string> names;
    names.reserve(allowed.size());
    for (const std::int64_t a : allowed) names.push_back(std::to_string(a));
    Fail(field, std::to_string(v) + " is not allowed; allowed: " + JoinNames(names));
  }
  return v;
}

std::uint64_t Checker::UInt(std::string_view field, std::uint64_t lo, std::uint64_t hi,
                            Presence presence) const {
  if (!Present(field, presence)) return 0;
  const std::uint64_t v = message_->GetReflection()->GetUInt64(*message_, Field(field));
  if (v < lo || v > hi) {
    Fail(field, std::to_string(v) + " is out of range; allowed " + std::to_string(lo) + ".." +
                    std::to_string(hi));
  }
  return v;
}

bool Checker::Bool(std::string_view field, Presence presence) const {
  if (!Present(field, presence)) return false;
  return message_->GetReflection()->GetBool(*message_, Field(field));
}

std::string Checker::String(std::string_view field, Presence presence) const {
  if (!Present(field, presence)) return "";
  return message_->GetReflection()->GetString(*message_, Field(field));
}

std::vector<std::string> Checker::Strings(std::string_view field) const {
  const pb::FieldDescriptor* fd = Field(field);
  const pb::Reflection* refl = message_->GetReflection();
  std::vector<std::string> v;
  v.reserve(static_cast<std::size_t>(refl->FieldSize(*message_, fd)));
  for (int i = 0; i < refl->FieldSize(*message_, fd); ++i) {
    v.push_back(refl->GetRepeatedString(*message_, fd, i));
  }
  return v;
}

std::string Checker::OneOf(std::string_view field, const std::vector<std::string>& allowed,
                           Presence presence) const {
  if (!Present(field, presence)) return "";
  std::string v = message_->GetReflection()->GetString(*message_, Field(field));
  if (std::find(allowed.begin(), allowed.end(), v) == allowed.end()) {
    Fail(field, "unknown value '" + v + "'; allowed: " + JoinNames(allowed));
  }
  return v;
}

void Checker::Fail(std::string_view field, std::string_view problem) const {
  FailAt(field, -1, problem);
}

void Checker::FailAt(std::string_view field, int index, std::string_view problem) const {
  FieldPath path = base_;
  path.push_back({Field(field), index});
  locator_->Fail(path, problem);
}

void Checker::FailHere(std::string_view problem) const { locator_->Fail(base_, problem); }

}  // namespace dcada::config::internal
