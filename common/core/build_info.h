#pragma once

#include <string>

namespace dcada::core {

/// `git describe --always --dirty` of the source tree this binary was built from, read when
/// called (so it is current after new commits), or "unknown" outside a git checkout.
std::string GitRevision();

/// Compiler name and version this binary was built with.
std::string CompilerVersion();

/// The current UTC time as ISO 8601 (e.g. 2026-12-14T02:10:00Z).
std::string UtcNow();

/// The command line as one string (arguments with spaces quoted).
std::string JoinCommandLine(int argc, const char* const* argv);

}  // namespace dcada::core
