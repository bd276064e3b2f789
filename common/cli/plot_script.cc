#include "common/cli/plot_script.h"

#include <spawn.h>
#include <spdlog/spdlog.h>
#include <sys/wait.h>

#include <cerrno>
#include <filesystem>

#include "common/cli/policy_source.h"

extern char** environ;

namespace dcada::cli {
namespace {

constexpr int kNoMatplotlib = 3;  // the plot scripts' exit status without matplotlib

// runs argv[0] (looked up on PATH) and waits; its exit status, or 127 when it cannot start
int Spawn(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  argv.reserve(args.size() + 1);
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (::posix_spawnp(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return 127;
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return 127;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace

bool RunPlotScript(const std::string& what, const std::string& script,
                   const std::vector<std::string>& args, std::string python) {
  const std::string relative = "deploy/plots/" + script;
  const auto path = FindCheckpoint(relative);
  if (!path) {
    spdlog::warn("{}: {} not found (set DCADA_HOME); no figures", what, relative);
    return false;
  }
  if (python.empty()) {
    python = std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  }
  std::vector<std::string> argv{python, path->string()};
  argv.insert(argv.end(), args.begin(), args.end());
  const int rc = Spawn(argv);
  if (rc == 0) return true;
  if (rc == kNoMatplotlib) {
    spdlog::warn(
        "{}: {} has no matplotlib (Debian: apt-get install python3-matplotlib); tables "
        "written, no figures",
        what, python);
  } else if (rc == 127) {
    spdlog::warn("{}: cannot run {}; tables written, no figures", what, python);
  } else {
    spdlog::warn("{}: {} {} exited with status {}; tables written, figures may be missing", what,
                 python, path->string(), rc);
  }
  return false;
}

}  // namespace dcada::cli
