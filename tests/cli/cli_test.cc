// the dcada binary as a user runs it: real process, real output
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "common/config/checkpoint.h"
#include "common/nn/policy.h"

namespace {

struct Result {
  int status = -1;
  std::string out;  // stdout and stderr interleaved
};

Result Dcada(const std::string& args) {
  const std::string cmd = std::string(DCADA_BINARY_DIR) + "/dcada " + args + " 2>&1";
  Result r;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), p) != nullptr) r.out += buf.data();
  const int raw = ::pclose(p);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return r;
}

Result DcadaStdout(const std::string& args) { return Dcada(args + " --log-level off"); }

std::vector<nlohmann::json> JsonLines(const std::string& text) {
  std::vector<nlohmann::json> lines;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty()) lines.push_back(nlohmann::json::parse(line));
  }
  return lines;
}

std::filesystem::path TempPath(const std::string& name) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("dcada_cli_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir / name;
}

TEST(CliTest, DescribeH3ReportsLayoutAndSuites) {
  const Result r = DcadaStdout("describe --env warehouse --level H3");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["obs_dim"], 73);
  ASSERT_EQ(j["segments"].size(), 6U);
  EXPECT_EQ(j["segments"][2]["name"], "extra");
  EXPECT_EQ(j["segments"][2]["size"], 5);
  EXPECT_EQ(j["segments"][5]["offset"], 57);
  ASSERT_EQ(j["robots"].size(), 4U);
  // H3: R1 LiDAR 8.0/32 no camera; R2 RGB only; R3 depth only; R4 LiDAR 3.0/8 RGB + depth
  EXPECT_EQ(j["robots"][0]["lidar"]["native_rays"], 32);
  EXPECT_EQ(j["robots"][0]["rgb"], false);
  EXPECT_TRUE(j["robots"][1]["lidar"].is_null());
  EXPECT_EQ(j["robots"][1]["rgb"], true);
  EXPECT_EQ(j["robots"][2]["depth"], true);
  EXPECT_EQ(j["robots"][2]["rgb"], false);
  EXPECT_EQ(j["robots"][3]["lidar"]["range"], 3.0);
  for (const char* env : {"search_rescue", "mapping"}) {
    const auto d = nlohmann::json::parse(DcadaStdout(std::string("describe --env ") + env).out);
    EXPECT_EQ(d["obs_dim"], std::string(env) == "mapping" ? 70 : 71);
  }
}

TEST(CliTest, DescribeListsTheTransformBlocks) {
  // phi = (W_e, b_e, W_h, b_h, W_d, b_d), no LayerNorm gain or bias: 65 d + 1,088 parameters
  const Result r = DcadaStdout("describe --env mapping --level H3");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto t = nlohmann::json::parse(r.out)["transform"];
  EXPECT_EQ(t["num_params"], 32 * 70 + 32 + 32 * 32 + 32 + 70 * 32 + 70);
  EXPECT_EQ(t["num_params"], 5638);
  const std::vector<std::string> names = {"W_e", "b_e", "W_h", "b_h", "W_d", "b_d"};
  const std::vector<nlohmann::json> shapes = {{32, 70}, {32}, {32, 32}, {32}, {70, 32}, {70}};
  ASSERT_EQ(t["blocks"].size(), names.size()) << t.dump();
  int offset = 0;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const auto& b = t["blocks"][i];
    EXPECT_EQ(b["name"], names[i]);
    EXPECT_EQ(b["shape"], shapes[i]) << names[i];
    EXPECT_EQ(b["offset"], offset) << names[i];
    int size = 1;
    for (const auto& n : b["shape"]) size *= n.get<int>();
    EXPECT_EQ(b["size"], size) << names[i];
    offset += size;
  }
  EXPECT_EQ(offset, 5638);
  for (const auto& [env, params] :
       {std::pair{"warehouse", 5833}, std::pair{"search_rescue", 5703}}) {
    const auto d = nlohmann::json::parse(DcadaStdout(std::string("describe --env ") + env).out);
    EXPECT_EQ(d["transform"]["num_params"], params) << env;
  }
}

TEST(CliTest, WorldPresetReachesDescribeAndRolloutAndGuardsTheCheckpoint) {
  const auto d = nlohmann::json::parse(DcadaStdout("describe --world paper --env mapping").out);
  EXPECT_EQ(d["world"], "paper");
  EXPECT_EQ(nlohmann::json::parse(DcadaStdout("describe --env mapping").out)["world"], "default");
  // zero action in the paper mapping world: the four start blocks of 7 x 7 cells, 196 of 400
  const Result r =
      DcadaStdout("rollout --world paper --env mapping --level H0 --episodes 2 --zero-action");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto summary = JsonLines(r.out).back();
  EXPECT_EQ(summary["world"], "paper");
  EXPECT_DOUBLE_EQ(summary["mean_progress"].get<double>(), 0.49);
  // a default-world policy in the paper world is refused, naming both presets
  const Result wrong =
      Dcada("rollout --world paper --env mapping --episodes 1 --checkpoint checkpoints/mapping.pb");
  EXPECT_NE(wrong.status, 0);
  EXPECT_NE(wrong.out.find("trained in world preset 'default'"), std::string::npos) << wrong.out;
  EXPECT_NE(wrong.out.find("this run uses world 'paper'"), std::string::npos) << wrong.out;
  const Result unknown = Dcada("describe --world published");
  EXPECT_EQ(unknown.status, 2);
  EXPECT_NE(unknown.out.find("--world: unknown value 'published'; allowed: default, paper"),
            std::string::npos)
      << unknown.out;
}

TEST(CliTest, RolloutPrintsOneLinePerEpisodeAndASummary) {
  const Result r = DcadaStdout(
      "rollout --env search_rescue --level H1 --episodes 3 --seed 4 "
      "--random-policy");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto lines = JsonLines(r.out);
  ASSERT_EQ(lines.size(), 4U);
  double sum = 0;
  for (int e = 0; e < 3; ++e) {
    const auto& l = lines[static_cast<std::size_t>(e)];
    EXPECT_EQ(l["episode"], e);
    for (const char* key :
         {"reward", "success", "progress", "steps", "collisions", "found", "rescued"}) {
      EXPECT_TRUE(l.contains(key)) << key;
    }
    EXPECT_GT(l["steps"].get<int>(), 0);
    EXPECT_LE(l["steps"].get<int>(), 500);
    sum += l["reward"].get<double>();
  }
  const auto& s = lines[3];
  EXPECT_EQ(s["summary"], true);
  EXPECT_EQ(s["episodes"], 3);
  EXPECT_DOUBLE_EQ(s["mean_reward"].get<double>(), sum / 3);
  EXPECT_EQ(s["policy"], "random-init(seed=4)");
}

TEST(CliTest, RolloutIsDeterministicPerSeed) {
  auto episodes = [](const std::string& args) {
    auto lines = JsonLines(DcadaStdout(args).out);
    lines.pop_back();  // the summary carries wall-clock figures
    return lines;
  };
  const std::string base = "rollout --env mapping --level H2 --stress combined --episodes 2 ";
  EXPECT_EQ(episodes(base + "--seed 7 --random-policy"),
            episodes(base + "--seed 7 --random-policy"));
  EXPECT_NE(episodes(base + "--seed 7 --random-policy"),
            episodes(base + "--seed 8 --random-policy"));
  // the zero-action reference differs from the policy
  EXPECT_NE(episodes(base + "--seed 7 --zero-action"), episodes(base + "--seed 7 --random-policy"));
}

TEST(CliTest, DropModalityIsATeamWithoutThatSensor) {
  // --drop-modality rgb at H0 is the H0 team with has_rgb false on every robot, episode by episode
  auto run = [](const std::string& args) {
    auto lines = JsonLines(DcadaStdout(args).out);
    EXPECT_FALSE(lines.empty()) << args;
    const nlohmann::json summary = lines.empty() ? nlohmann::json() : lines.back();
    if (!lines.empty()) lines.pop_back();
    return std::make_pair(lines, summary);
  };
  const auto cfg = TempPath("no_rgb.pbtxt");
  {
    std::ofstream f(cfg);
    f << "env: \"mapping\"\nlevel: \"custom\"\n";
    for (int i = 0; i < 4; ++i) {
      f << "robots { has_lidar: true lidar_range: 5.0 lidar_rays: 16 has_rgb: false has_depth: "
           "true fov_deg: 60 }\n";
    }
  }
  const std::string episodes = " --episodes 3 --seed 5";
  const auto dropped = run("rollout --env mapping --level H0 --drop-modality rgb" + episodes);
  const auto team = run("rollout --config " + cfg.string() + episodes);
  const auto full = run("rollout --env mapping --level H0" + episodes);
  ASSERT_EQ(dropped.first.size(), 3U);
  EXPECT_EQ(dropped.first, team.first);
  EXPECT_NE(dropped.first, full.first);
  EXPECT_EQ(dropped.second["dropped_modalities"], nlohmann::json::array({"rgb"}));
  EXPECT_EQ(full.second["dropped_modalities"], nlohmann::json::array());
  EXPECT_EQ(dropped.second["mean_reward"], team.second["mean_reward"]);

  // repeatable, listed in layout order once each; the table names them; a bad name exits 2
  const auto two =
      run("rollout --env mapping --level H0 --drop-modality depth --drop-modality lidar "
          "--drop-modality depth --episodes 1 --seed 5");
  EXPECT_EQ(two.second["dropped_modalities"], nlohmann::json::array({"lidar", "depth"}));
  EXPECT_NE(two.first, run("rollout --env mapping --level H0 --episodes 1 --seed 5").first);
  const Result table = DcadaStdout(
      "rollout --env mapping --level H0 --drop-modality rgb --episodes 1 --format table");
  EXPECT_NE(table.out.find("mapping H0 (clean), without rgb, "), std::string::npos) << table.out;
  const Result bad = Dcada("rollout --drop-modality sonar --episodes 1");
  EXPECT_EQ(bad.status, 2) << bad.out;
  EXPECT_NE(bad.out.find("--drop-modality"), std::string::npos) << bad.out;
}

TEST(CliTest, TableFormatAndOutFile) {
  const auto out = TempPath("episodes.jsonl");
  const Result r =
      DcadaStdout("rollout --episodes 2 --format table --zero-action --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("| episode | reward | success | progress | steps |"), std::string::npos);
  EXPECT_NE(r.out.find("mapping H3 (clean), zero-action"), std::string::npos) << r.out;
  std::ifstream in(out);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(JsonLines(text.str()).size(), 3U);
}

TEST(CliTest, BadConfigNamesFileLineFieldAndAllowedValues) {
  const auto cfg = TempPath("bad.pbtxt");
  std::ofstream(cfg) << "env: \"mapping\"\nlevel: \"H7\"\n";
  const Result r = Dcada("describe --config " + cfg.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find(cfg.string() + ":2:1: field 'level': unknown value 'H7'; allowed: H0, H1, "
                                      "H2, H3"),
            std::string::npos)
      << r.out;
  const Result flag = Dcada("rollout --stress loud");
  EXPECT_EQ(flag.status, 2);
  EXPECT_NE(flag.out.find("--stress: unknown value 'loud'; allowed: clean, noise, dropout, delay, "
                          "combined"),
            std::string::npos)
      << flag.out;
}

TEST(CliTest, WrongCheckpointNamesBothEnvironmentsAndLayouts) {
  dcada::nn::PolicyArch arch;
  arch.obs_dim = 73;
  const auto file = TempPath("warehouse.pb");
  dcada::config::SaveCheckpoint(
      file, dcada::nn::Policy::Random(arch, 1),
      dcada::config::MakeMeta(dcada::sim::EnvKind::kWarehouse, "test", 1, 0));
  const Result r = Dcada("rollout --env mapping --episodes 1 --checkpoint " + file.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("'warehouse'"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("'mapping'"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("warehouse:pos@0+2"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("mapping:pos@0+2"), std::string::npos) << r.out;
  // the same checkpoint in its own environment runs
  const Result ok =
      DcadaStdout("rollout --env warehouse --episodes 1 --checkpoint " + file.string());
  EXPECT_EQ(ok.status, 0) << ok.out;
  EXPECT_NE(ok.out.find("\"policy\":\"checkpoint " + file.string()), std::string::npos) << ok.out;
  std::filesystem::remove_all(file.parent_path());
}

TEST(CliTest, HelpListsCommands) {
  const Result r = Dcada("--help");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("describe"), std::string::npos);
  EXPECT_NE(r.out.find("rollout"), std::string::npos);
}

TEST(CliTest, RunLaunchAndQosSweepShareTheRunFlags) {
  // one registration of the run flags: the same options, with the same help, on all three
  const auto line_of = [](const std::string& help, const std::string& flag) {
    const std::size_t at = help.find("  " + flag + " ");
    if (at == std::string::npos) return std::string();
    return help.substr(at, help.find('\n', at) - at);
  };
  const Result run = Dcada("run --help");
  const Result launch = Dcada("launch --help");
  const Result qos = Dcada("qos-sweep --help");
  ASSERT_EQ(run.status, 0);
  ASSERT_EQ(launch.status, 0);
  ASSERT_EQ(qos.status, 0);
  for (const char* flag :
       {"--env", "--level", "--stress", "--seed", "--method", "--ablation", "--checkpoint"}) {
    const std::string expected = line_of(run.out, flag);
    ASSERT_FALSE(expected.empty()) << flag;
    EXPECT_EQ(line_of(launch.out, flag), expected) << flag;
    EXPECT_EQ(line_of(qos.out, flag), expected) << flag;
  }
  EXPECT_FALSE(line_of(qos.out, "--base").empty());  // qos-sweep names its config --base
  EXPECT_TRUE(line_of(qos.out, "--config").empty());
  // qos-sweep keeps its own check of --budget: a CLI11 validation error, exit status 2 as
  // every command-line error
  EXPECT_EQ(Dcada("qos-sweep --budget 0 --out /nonexistent/x").status, 2);
  EXPECT_EQ(Dcada("run --budget 0 --out /nonexistent/x").status, 2);  // the config's check
}

TEST(CliTest, EveryCommandLineErrorExitsTwoAndNoValueWrapsAround) {
  const Result minus = Dcada("run --seed -1 --out /nonexistent/x");
  EXPECT_EQ(minus.status, 2);
  EXPECT_NE(minus.out.find("--seed: -1 is out of range; allowed 0..18446744073709551615"),
            std::string::npos)
      << minus.out;
  EXPECT_EQ(Dcada("run --seed 18446744073709551616 --out /nonexistent/x").status, 2);
  EXPECT_EQ(Dcada("launch --budget -5 --out /nonexistent/x").status, 2);
  EXPECT_EQ(Dcada("run --no-such-flag").status, 2);
  EXPECT_EQ(Dcada("no-such-command").status, 2);
  EXPECT_EQ(Dcada("run --max-batch 17 --out /nonexistent/x").status, 2);
  EXPECT_EQ(Dcada("--help").status, 0);
}

// every numeric flag's error names the flag and its real range: no wrapped value, no
// 300-digit bound of a double, no bare "could not convert"
TEST(CliTest, RangeErrorsNameTheFlagAndItsRealBounds) {
  struct Case {
    const char* args;
    const char* message;
  };
  const Case cases[] = {
      {"run --budget 99999999999999999999999",
       "--budget: 99999999999999999999999 is out of range; allowed 1..1000000000000"},
      {"run --budget 0", "--budget: 0 is out of range; allowed 1..1000000000000"},
      {"run --budget -1", "--budget: -1 is out of range; allowed 1..1000000000000"},
      {"run --budget 1e6", "--budget: '1e6' is not a whole number; allowed 1..1000000000000"},
      {"run --seed -1", "--seed: -1 is out of range; allowed 0..18446744073709551615"},
      {"run --seed 18446744073709551616",
       "--seed: 18446744073709551616 is out of range; allowed 0..18446744073709551615"},
      {"run --max-batch 0", "--max-batch: 0 is out of range; allowed 1..16"},
      {"run --max-batch 99999999999", "--max-batch: 99999999999 is out of range; allowed 1..16"},
      {"run --progress-seconds -1",
       "--progress-seconds: -1 is out of range; allowed a number >= 0"},
      {"launch --domain 999", "--domain: 999 is out of range; allowed 0..232"},
      {"launch --domain -1", "--domain: -1 is out of range; allowed 0..232"},
      {"launch --omit-robot 4", "--omit-robot: 4 is out of range; allowed 0..3"},
      {"launch --action-timeout-ms -1",
       "--action-timeout-ms: -1 is out of range; allowed a number >= 0"},
      {"launch --timeout 1e999", "--timeout: 1e999 is out of range; allowed a number >= 0"},
      {"sweep --plan x --jobs 0", "--jobs: 0 is out of range; allowed 1..256"},
      {"sweep --plan x --budget 0", "--budget: 0 is out of range; allowed 1..1000000000000"},
      {"qos-sweep --budget 0", "--budget: 0 is out of range; allowed 1..1000000000000"},
      {"qos-sweep --budget 99999999999999999999",
       "--budget: 99999999999999999999 is out of range; allowed 1..1000000000000"},
      {"rollout --episodes 99999999999",
       "--episodes: 99999999999 is out of range; allowed 1..2147483647"},
      {"pretrain --env mapping --steps 0",
       "--steps: 0 is out of range; allowed 1..9223372036854775807"},
      {"pretrain --env mapping --lr 0", "--lr: 0 is out of range; allowed a number > 0"},
      {"security init x --domain 999", "--domain: 999 is out of range; allowed 0..232"},
  };
  for (const Case& c : cases) {
    const Result r = Dcada(std::string(c.args) + " --out /nonexistent/x");
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.out;
    EXPECT_EQ(r.out.substr(0, r.out.find('\n')), c.message) << c.args << "\n" << r.out;
  }
}

// a run directory with an earlier run's results is refused, and --overwrite removes them
TEST(CliTest, RunRefusesAnEarlierRunsDirectoryUnlessOverwritten) {
  const std::filesystem::path dir = TempPath("reuse");
  std::filesystem::remove_all(dir);
  const std::string args = "run --env mapping --budget 200 --method shared --out " + dir.string();
  ASSERT_EQ(Dcada(args).status, 0);
  std::ofstream(dir / "wire.json") << "{}";
  const auto summary = [&] {
    std::ifstream in(dir / "summary.json");
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::string first = summary();
  const Result again = Dcada(args);
  EXPECT_EQ(again.status, 2) << again.out;
  EXPECT_NE(again.out.find("dcada: error: --out " + dir.string() +
                           ": holds the results of an earlier run (summary.json, episodes.jsonl, "
                           "metadata.json, experiment.pbtxt, wire.json, journal/); pass "
                           "--overwrite to remove them and run again there, or choose another "
                           "--out"),
            std::string::npos)
      << again.out;
  EXPECT_TRUE(std::filesystem::exists(dir / "wire.json"));
  const Result over = Dcada(args + " --overwrite");
  EXPECT_EQ(over.status, 0) << over.out;
  EXPECT_FALSE(std::filesystem::exists(dir / "wire.json"));
  EXPECT_EQ(summary().substr(0, 40), first.substr(0, 40));
  std::filesystem::remove_all(dir);
}

TEST(CliTest, ResumeContinuesTheRecordedRunOnly) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("dcada_cli_resume_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  ASSERT_EQ(Dcada("run --env mapping --budget 300 --method shared --out " + dir.string()).status,
            0);
  // a finished run resumes to nothing, and prints its summary
  const Result done = Dcada("run --resume " + dir.string());
  EXPECT_EQ(done.status, 0) << done.out;
  EXPECT_NE(done.out.find("nothing to resume"), std::string::npos) << done.out;
  EXPECT_NE(done.out.find("\"schema\":\"dcada.run_summary.v1\""), std::string::npos) << done.out;
  // --resume takes the recorded experiment: no experiment flags
  const Result flags = Dcada("run --resume " + dir.string() + " --budget 500");
  EXPECT_EQ(flags.status, 2) << flags.out;
  EXPECT_NE(flags.out.find("--resume continues the experiment recorded in"), std::string::npos)
      << flags.out;
  // a directory without a journal has nothing to resume
  const auto empty = dir / "empty";
  std::filesystem::create_directories(empty);
  const Result none = Dcada("launch --resume " + empty.string());
  EXPECT_EQ(none.status, 2) << none.out;
  EXPECT_NE(none.out.find("experiment.pbtxt"), std::string::npos) << none.out;
  std::filesystem::remove_all(dir);
}

}  // namespace
