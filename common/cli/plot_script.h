#pragma once
// The figures of `dcada report` and `dcada qos-sweep`: a script of deploy/plots/ run with the
// system's python3 (Debian's has matplotlib). Missing figures are a warning, never an error.

#include <string>
#include <vector>

namespace dcada::cli {

/// Runs `python deploy/plots/<script> args...` and waits; `what` prefixes the warnings. python
/// empty: /usr/bin/python3 when present, else python3 on PATH. Returns true when the script
/// exited with status 0.
bool RunPlotScript(const std::string& what, const std::string& script,
                   const std::vector<std::string>& args, std::string python);

}  // namespace dcada::cli
