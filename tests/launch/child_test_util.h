#pragma once
// test helpers: executable stand-in scripts and checks that a process is gone

#include <gtest/gtest.h>
#include <signal.h>

#include <cerrno>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

namespace dcada::launch::test {

// writes an executable /bin/sh script
inline std::filesystem::path WriteScript(const std::filesystem::path& file,
                                         const std::string& body) {
  {
    std::ofstream out(file, std::ios::binary);
    out << "#!/bin/sh\n" << body << "\n";
  }
  std::filesystem::permissions(file, std::filesystem::perms::owner_all);
  return file;
}

// true when no process with this id exists (kill fails with ESRCH)
inline bool Gone(pid_t pid) { return ::kill(pid, 0) != 0 && errno == ESRCH; }

// the process is gone or a zombie that is not ours to reap (a killed grandchild, reparented)
inline bool DeadWithin(pid_t pid, std::chrono::milliseconds limit) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < deadline) {
    if (Gone(pid)) return true;
    std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
    std::string line;
    std::getline(stat, line);
    const auto close = line.rfind(')');
    if (close != std::string::npos && close + 2 < line.size() && line[close + 2] == 'Z') {
      return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

// waits until the file exists (a stand-in says it is ready)
inline bool WaitForFile(const std::filesystem::path& file, std::chrono::milliseconds limit) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (!std::filesystem::exists(file)) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

inline std::string ReadFile(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace dcada::launch::test
