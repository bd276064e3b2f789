#pragma once
// test helpers of the distributed runtime's tests: a temporary run directory, the dcada binary
// as a child process of the test, the processes still running for a run, a domain id per test

#include <gtest/gtest.h>
#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "common/launch/supervisor.h"

namespace dcada::dds::test {

class TempDir {
 public:
  TempDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "dcada-dds-XXXXXX").string();
    path_ = mkdtemp(tmpl.data());
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

inline std::string ReadFile(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// the command line of a process, arguments separated by blanks
inline std::string CommandLine(pid_t pid) {
  std::string cmd = ReadFile("/proc/" + std::to_string(pid) + "/cmdline");
  std::replace(cmd.begin(), cmd.end(), '\0', ' ');
  return cmd;
}

// the processes whose command line mentions `needle` (the run directory); zombies do not count
inline std::vector<pid_t> ProcessesMentioning(const std::string& needle) {
  std::vector<pid_t> pids;
  for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const auto pid = static_cast<pid_t>(std::stol(name));
    if (CommandLine(pid).find(needle) == std::string::npos) continue;
    // a zombie has been stopped already
    const std::string stat = ReadFile(entry.path() / "stat");
    const auto close = stat.rfind(')');
    if (close != std::string::npos && close + 2 < stat.size() && stat[close + 2] == 'Z') continue;
    pids.push_back(pid);
  }
  return pids;
}

inline std::vector<std::string> Dcada(std::vector<std::string> args) {
  args.insert(args.begin(), std::string(DCADA_BINARY_DIR) + "/dcada");
  return args;
}

// a child process of the test (the launcher, or dcada run), reaped by the test
class Child {
 public:
  Child(const std::vector<std::string>& argv, const std::filesystem::path& log) : log_(log) {
    index_ = sup_.Start({"child", argv, log});
  }
  bool running() {
    sup_.Poll();
    return sup_.result(index_).running();
  }
  // the exit code, or -1 when it had to be stopped
  int Wait(std::chrono::seconds limit = std::chrono::seconds(240)) {
    const auto deadline = std::chrono::steady_clock::now() + limit;
    while (running() && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    sup_.StopAll(std::chrono::milliseconds(3000), std::chrono::milliseconds(20));
    const launch::ChildResult& r = sup_.result(index_);
    return r.state == launch::ChildState::kExited ? r.exit_code : -1;
  }
  std::string log() const { return ReadFile(log_); }
  pid_t pid() const { return sup_.result(index_).pid; }

 private:
  launch::Supervisor sup_;
  std::size_t index_ = 0;
  std::filesystem::path log_;
};

// the pid of the run's process whose command line holds `marker` (e.g. "--robot 2"), once the
// coordinator has started the run in `run` (up to 60 s, while the launcher runs); -1 if none
inline pid_t WhenRunning(const std::filesystem::path& run, const std::string& marker,
                         Child* launcher) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (ReadFile(run / "logs" / "coordinator.log").find("starting the run") == std::string::npos &&
         std::chrono::steady_clock::now() < deadline && launcher->running()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  for (const pid_t p : ProcessesMentioning(run.string())) {
    if (CommandLine(p).find(marker) != std::string::npos) return p;
  }
  return -1;
}

inline std::vector<std::string> RunFlags(const std::string& method, const std::string& budget) {
  return {"--env", "mapping", "--level", "H3",       "--method",
          method,  "--seed",  "3",       "--budget", budget};
}

// one unused domain id per test process, away from the launcher's choices (0..101)
inline std::uint32_t TestDomain(int offset) {
  return 120 + static_cast<std::uint32_t>((getpid() * 7 + offset) % 100);
}

}  // namespace dcada::dds::test
