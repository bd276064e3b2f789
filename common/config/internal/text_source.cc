#include "common/config/internal/text_source.h"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/io/tokenizer.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

#include "common/config/config_error.h"
#include "common/config/embedded_files.h"

namespace dcada::config::internal {
namespace {

// keeps the first error of the text parser with its (1-based) line and column
class FirstErrorCollector : public pb::io::ErrorCollector {
 public:
  void AddError(int line, pb::io::ColumnNumber column, const std::string& message) override {
    if (!has_error_) {
      has_error_ = true;
      line_ = line + 1;
      column_ = column + 1;
      message_ = message;
    }
  }
  void AddWarning(int /*line*/, pb::io::ColumnNumber /*column*/,
                  const std::string& /*message*/) override {}

  bool has_error() const { return has_error_; }
  std::string Describe(const std::string& source) const {
    return source + ":" + std::to_string(line_) + ":" + std::to_string(column_) + ": " + message_;
  }

 private:
  bool has_error_ = false;
  int line_ = 0;
  int column_ = 0;
  std::string message_;
};

}  // namespace

void ParseText(std::string_view text, const std::string& source, pb::Message* message,
               pb::TextFormat::ParseInfoTree* tree) {
  FirstErrorCollector errors;
  pb::TextFormat::Parser parser;
  parser.RecordErrorsTo(&errors);
  parser.WriteLocationsTo(tree);
  const bool ok = parser.ParseFromString(std::string(text), message);
  if (errors.has_error()) throw ConfigError(errors.Describe(source));
  if (!ok) throw ConfigError(source + ": cannot parse as " + message->GetTypeName());
}

std::string ReadTextFile(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw ConfigError(path.string() + ": cannot read config file: it is a directory");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw ConfigError(path.string() + ": cannot read config file: " + std::strerror(errno));
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw ConfigError(path.string() + ": cannot read config file");
  return text.str();
}

std::string_view EmbeddedText(std::string_view path) {
  const auto text = EmbeddedFile(path);
  if (!text) throw ConfigError(std::string(path) + ": not embedded in this binary");
  return *text;
}

std::string EmbeddedSource(std::string_view path) { return std::string(path) + " (embedded)"; }

void OverrideMerge(const pb::Message& src, pb::Message* dst) {
  const pb::Reflection* src_refl = src.GetReflection();
  const pb::Reflection* dst_refl = dst->GetReflection();
  std::vector<const pb::FieldDescriptor*> fields;
  src_refl->ListFields(src, &fields);

  // singular messages recurse; what remains (scalars and lists) is merged in one go
  std::unique_ptr<pb::Message> rest(src.New());
  rest->CopyFrom(src);
  for (const pb::FieldDescriptor* field : fields) {
    if (field->is_repeated()) {
      dst_refl->ClearField(dst, field);
    } else if (field->cpp_type() == pb::FieldDescriptor::CPPTYPE_MESSAGE) {
      OverrideMerge(src_refl->GetMessage(src, field), dst_refl->MutableMessage(dst, field));
      rest->GetReflection()->ClearField(rest.get(), field);
    }
  }
  dst->MergeFrom(*rest);
}

}  // namespace dcada::config::internal
