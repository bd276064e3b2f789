// `dcada wire` on a copy of the fixture's run directory.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/cli/commands.h"

namespace dcada::cli {
namespace {

namespace fs = std::filesystem;

TEST(WireCommand, WritesWireJsonAndMarkdown) {
  const fs::path fixtures = fs::path(DCADA_SOURCE_DIR) / "tests/wire/fixtures";
  const fs::path dir = fs::path(::testing::TempDir()) / "dcada_wire_command_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy(fixtures / "small_run", dir, fs::copy_options::recursive);
  fs::copy_file(fixtures / "small_run.pcap", dir / "capture.pcap");
  WireOptions opts;
  opts.run_dirs = {dir.string()};
  std::ostringstream out;
  ASSERT_EQ(RunWire(opts, out), 0);
  const auto line = nlohmann::json::parse(out.str());
  EXPECT_EQ(line["samples_on_wire"], line["team_messages"]);
  std::ifstream in(dir / "wire.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["schema"], "dcada.wire.v1");
  EXPECT_GT(j["channels"]["discovery"]["total"]["rtps_bytes"].get<std::uint64_t>(), 0U);
  EXPECT_TRUE(fs::exists(dir / "wire.md"));
  opts.pcaps = {(dir / "missing.pcap").string()};
  EXPECT_THROW(RunWire(opts, out), std::runtime_error);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace dcada::cli
