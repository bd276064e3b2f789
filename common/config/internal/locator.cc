#include "common/config/internal/locator.h"

#include "common/config/config_error.h"

namespace dcada::config::internal {
namespace {

const pb::FieldDescriptor* FindField(const pb::Message& message, std::string_view name) {
  const pb::FieldDescriptor* field = message.GetDescriptor()->FindFieldByName(std::string(name));
  if (field == nullptr) {
    throw std::logic_error("config: " + message.GetTypeName() + " has no field " +
                           std::string(name));
  }
  return field;
}

// whether the first len steps of path are set in message (a list counts as set when non-empty)
bool Present(const pb::Message* message, const FieldPath& path, std::size_t len) {
  if (message == nullptr) return false;
  for (std::size_t i = 0; i < len; ++i) {
    const pb::Reflection* refl = message->GetReflection();
    const PathStep& step = path[i];
    const bool last = i + 1 == len;
    if (step.field->is_repeated()) {
      const int size = refl->FieldSize(*message, step.field);
      if (size == 0 || step.index >= size) return false;
      if (!last && step.index >= 0)
        message = &refl->GetRepeatedMessage(*message, step.field, step.index);
    } else {
      if (!refl->HasField(*message, step.field)) return false;
      if (!last && step.field->cpp_type() == pb::FieldDescriptor::CPPTYPE_MESSAGE) {
        message = &refl->GetMessage(*message, step.field);
      }
    }
  }
  return true;
}

// 1-based "line:column" of the first len steps of path, or "" when unknown
std::string LocationText(const pb::TextFormat::ParseInfoTree* tree, const FieldPath& path,
                         std::size_t len) {
  if (tree == nullptr || len == 0) return "";
  auto index_of = [](const PathStep& step) {
    if (!step.field->is_repeated()) return -1;
    return step.index < 0 ? 0 : step.index;
  };
  for (std::size_t i = 0; i + 1 < len; ++i) {
    tree = tree->GetTreeForNested(path[i].field, index_of(path[i]));
    if (tree == nullptr) return "";
  }
  const auto location = tree->GetLocation(path[len - 1].field, index_of(path[len - 1]));
  if (location.line < 0) return "";
  return std::to_string(location.line + 1) + ":" + std::to_string(location.column + 1);
}

std::string FlagName(const std::string& path) {
  if (path == "method.name") return "--method";
  if (path == "method.ablation") return "--ablation";
  if (path == "transport.profile") return "--transport";
  if (path == "transport.interface") return "--interface";
  if (path == "transport.peer") return "--peer";
  if (path == "transport.multicast") return "--multicast";
  if (path == "transport.max_message_size") return "--max-message-size";
  if (path == "transport.world_qos") return "--qos";
  if (path == "transport.team_qos") return "--team-qos";
  if (path == "transport.logger_qos") return "--logger-qos";
  if (path == "transport.action_timeout_ms") return "--action-timeout-ms";
  if (path == "transport.observation_qos") return "--observation-qos";
  if (path == "transport.action_qos") return "--action-qos";
  if (path == "transport.rollout_qos") return "--rollout-qos";
  if (path == "transport.qos_file") return "--qos-file";
  if (path.rfind("transport.topic_qos", 0) == 0) return "--topic-qos";
  if (path == "max_batch") return "--max-batch";
  return "--" + path;
}

std::string FileError(const Layer& layer, const std::string& location, const FieldPath& path,
                      std::string_view problem) {
  std::string where = layer.source;
  if (!location.empty()) where += ":" + location;
  return where + ": field '" + layer.prefix + PathText(path) + "': " + std::string(problem);
}

}  // namespace

std::string PathText(const FieldPath& path) {
  std::string text;
  for (const PathStep& step : path) {
    if (!text.empty()) text += ".";
    text += step.field->name();
    if (step.field->is_repeated() && step.index >= 0) {
      text += '[';
      text += std::to_string(step.index);
      text += ']';
    }
  }
  return text;
}

Layer SubLayer(const Layer& parent, std::string_view field) {
  Layer layer{parent.source, nullptr, nullptr, parent.prefix + std::string(field) + ".",
              parent.flags};
  if (parent.message == nullptr) return layer;
  const pb::FieldDescriptor* fd = FindField(*parent.message, field);
  const pb::Reflection* refl = parent.message->GetReflection();
  if (refl->HasField(*parent.message, fd)) layer.message = &refl->GetMessage(*parent.message, fd);
  if (parent.tree != nullptr) layer.tree = parent.tree->GetTreeForNested(fd, -1);
  return layer;
}

Layer EntryLayer(const Layer& parent, std::string_view field, int index) {
  Layer layer{parent.source, nullptr, nullptr,
              parent.prefix + std::string(field) + "[" + std::to_string(index) + "].",
              parent.flags};
  if (parent.message == nullptr) return layer;
  const pb::FieldDescriptor* fd = FindField(*parent.message, field);
  const pb::Reflection* refl = parent.message->GetReflection();
  if (index >= refl->FieldSize(*parent.message, fd)) return layer;
  layer.message = &refl->GetRepeatedMessage(*parent.message, fd, index);
  if (parent.tree != nullptr) layer.tree = parent.tree->GetTreeForNested(fd, index);
  return layer;
}

void Locator::Fail(const FieldPath& path, std::string_view problem) const {
  // the layer that set the value itself
  for (const Layer& layer : layers_) {
    if (!Present(layer.message, path, path.size())) continue;
    if (layer.flags)
      throw ConfigError(FlagName(layer.prefix + PathText(path)) + ": " + std::string(problem));
    throw ConfigError(FileError(layer, LocationText(layer.tree, path, path.size()), path, problem));
  }
  // a missing value: the nearest enclosing block that a file sets
  for (std::size_t len = path.size(); len-- > 0;) {
    for (const Layer& layer : layers_) {
      if (layer.flags || !Present(layer.message, path, len)) continue;
      throw ConfigError(FileError(layer, LocationText(layer.tree, path, len), path, problem));
    }
  }
  const std::string source = layers_.empty() ? std::string("config") : layers_.back().source;
  throw ConfigError(source + ": field '" + PathText(path) + "': " + std::string(problem));
}

}  // namespace dcada::config::internal
