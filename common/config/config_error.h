#pragma once

#include <stdexcept>

namespace dcada::config {

/// A config that cannot be read, parsed or validated. The message says where and why:
///   "<file>:<line>:<column>: field '<path>': <problem>"  (a value from a config file)
///   "<file>:<line>:<column>: <protobuf parser message>"  (a syntax error)
///   "--<flag>: <problem>"                                (a command-line override)
/// where <problem> is e.g. "0 is out of range; allowed 1..1024",
/// "unknown value 'mapp'; allowed: warehouse, search_rescue, mapping" or
/// "required field is missing". Embedded files are named "<path> (embedded)".
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace dcada::config
