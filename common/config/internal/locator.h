#pragma once
// internal: where a field of a layered config was set (file:line:column or a flag), so that a
// validation error points at the value that caused it

#include <google/protobuf/descriptor.h>
#include <google/protobuf/message.h>
#include <google/protobuf/text_format.h>

#include <string>
#include <string_view>
#include <vector>

namespace dcada::config::internal {

namespace pb = google::protobuf;

// one step of a field path; index is the element of a repeated field, -1 for a singular field
// or for a repeated field as a whole
struct PathStep {
  const pb::FieldDescriptor* field = nullptr;
  int index = -1;
};
using FieldPath = std::vector<PathStep>;

// "mapping.obstacles[2].r"
std::string PathText(const FieldPath& path);

// one source of values for the validated message: a parsed file, a sub-message of one, or the
// command-line flags. A layer with a null message sets nothing.
struct Layer {
  std::string source;  // display name of the file
  const pb::Message* message = nullptr;
  const pb::TextFormat::ParseInfoTree* tree = nullptr;  // null: no line numbers
  std::string prefix;  // how the file spells the validated message's fields, e.g. "env_params."
  bool flags = false;  // set by command-line flags: errors name the flag
};

// the layer of a singular sub-message field of parent's message ("env_params")
Layer SubLayer(const Layer& parent, std::string_view field);
// the layer of element index of a repeated message field ("method", 2)
Layer EntryLayer(const Layer& parent, std::string_view field, int index);

// the layers that produced a merged message, highest priority first
class Locator {
 public:
  Locator() = default;
  explicit Locator(Layer layer) { Add(std::move(layer)); }

  void Add(Layer layer) { layers_.push_back(std::move(layer)); }
  const std::vector<Layer>& layers() const { return layers_; }

  // throws ConfigError for the field at path (relative to the merged message), located at the
  // highest layer that sets it, else at the nearest enclosing block that some layer sets
  [[noreturn]] void Fail(const FieldPath& path, std::string_view problem) const;

 private:
  std::vector<Layer> layers_;
};

}  // namespace dcada::config::internal
