#pragma once
// internal: protobuf text files with their parse locations, and field-wise merging

#include <google/protobuf/message.h>
#include <google/protobuf/text_format.h>

#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <utility>

namespace dcada::config::internal {

namespace pb = google::protobuf;

// a parsed text file: its display name, the message and where each field was written
template <class M>
struct Parsed {
  std::string source;
  M message;
  std::unique_ptr<pb::TextFormat::ParseInfoTree> tree =
      std::make_unique<pb::TextFormat::ParseInfoTree>();
};

// parses text into message and tree; a syntax error throws ConfigError "source:line:col: ..."
void ParseText(std::string_view text, const std::string& source, pb::Message* message,
               pb::TextFormat::ParseInfoTree* tree);

// the whole file; throws ConfigError "path: cannot read config file: <reason>"
std::string ReadTextFile(const std::filesystem::path& path);

// an embedded file's text and display name "<path> (embedded)"; throws ConfigError if absent
std::string_view EmbeddedText(std::string_view path);
std::string EmbeddedSource(std::string_view path);

// field-wise override: every field set in src replaces dst's; singular messages merge
// recursively, a non-empty repeated field replaces the whole list
void OverrideMerge(const pb::Message& src, pb::Message* dst);

template <class M>
Parsed<M> ParseTextAs(std::string_view text, const std::string& source) {
  Parsed<M> parsed;
  parsed.source = source;
  ParseText(text, parsed.source, &parsed.message, parsed.tree.get());
  return parsed;
}

template <class M>
Parsed<M> ParseEmbedded(std::string_view path) {
  return ParseTextAs<M>(EmbeddedText(path), EmbeddedSource(path));
}

template <class M>
Parsed<M> ParseFile(const std::filesystem::path& path) {
  return ParseTextAs<M>(ReadTextFile(path), path.string());
}

}  // namespace dcada::config::internal
