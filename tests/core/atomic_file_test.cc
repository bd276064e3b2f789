#include "common/core/atomic_file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace dcada::core {
namespace {

std::string Read(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(AtomicFileTest, WritesReplacesAndLeavesNoTemporary) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("dcada_atomic_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  const auto file = dir / "sub" / "out.json";
  WriteFileAtomic(file, "first");
  EXPECT_EQ(Read(file), "first");
  WriteFileAtomic(file, "second, longer");
  EXPECT_EQ(Read(file), "second, longer");
  int entries = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir / "sub")) {
    EXPECT_EQ(e.path().filename(), "out.json");
    ++entries;
  }
  EXPECT_EQ(entries, 1);
  // a path below a regular file cannot be created: the error names the path
  try {
    WriteFileAtomic(file / "x", "y");
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find((file / "x").string()), std::string::npos) << e.what();
  }
  EXPECT_EQ(Read(file), "second, longer");
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace dcada::core
