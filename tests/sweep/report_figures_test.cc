// the PNG figures of `dcada report` through deploy/plots/report.py, when Debian's python3 has
// matplotlib (as on the project's machines)
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/cli/commands.h"
#include "tests/config/temp_dir.h"
#include "tests/sweep/synthetic_runs.h"

namespace dcada::sweep {
namespace {

using config::test::TempDir;
using test::ReadFile;
using test::WriteSyntheticSweep;

TEST(SweepReportTest, FiguresWithMatplotlib) {
  if (std::system("/usr/bin/python3 -c 'import matplotlib' 2>/dev/null") != 0) {
    GTEST_SKIP() << "/usr/bin/python3 has no matplotlib";
  }
  TempDir tmp;
  WriteSyntheticSweep(tmp.path());
  cli::ReportOptions opts;
  opts.dirs = {tmp.path().string()};
  opts.out = (tmp.path() / "out").string();
  opts.python = "/usr/bin/python3";
  std::ostringstream out;
  ASSERT_EQ(cli::RunReport(opts, out), 0);
  const auto line = nlohmann::json::parse(out.str());
  EXPECT_EQ(line["figures"].size(), 6U) << line.dump();
  for (const char* f : {"reward_vs_level.png", "success_heatmap.png", "threshold_curves.png"}) {
    EXPECT_GT(std::filesystem::file_size(tmp.path() / "out" / f), 1000U) << f;
  }
  const std::string md = ReadFile(tmp.path() / "out" / "report.md");
  EXPECT_NE(md.find("![H3 threshold sensitivity](threshold_curves.png)"), std::string::npos);
}

}  // namespace
}  // namespace dcada::sweep
