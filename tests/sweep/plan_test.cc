// sweep plans: parsing, error messages, the shipped plans' run lists, run paths and shards
#include "common/sweep/plan.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

#include "common/config/config_error.h"
#include "tests/config/temp_dir.h"

namespace dcada::sweep {
namespace {

using config::test::ConfigErrorOf;
using config::test::TempDir;

std::string ErrorOf(const std::string& text) {
  return ConfigErrorOf([&] { LoadPlanText(text, "p.pbtxt"); });
}

Plan Shipped(const std::string& name) {
  return LoadPlan(std::filesystem::path(DCADA_SOURCE_DIR) / "configs" / "sweeps" / name);
}

TEST(SweepPlanTest, ParsesProductsWithDefaults) {
  const Plan plan = LoadPlanText(
      "name: \"t\"\nbudget: 5000\n"
      "product { env: [\"mapping\"] level: [\"H1\", \"H3\"] method: [\"shared\"] seed: [4, 2] }\n"
      "product { env: \"warehouse\" level: \"H3\" method: \"dcada\" ablation: [\"m1\", \"m4\"]\n"
      "          stress: [\"noise\"] seed: 7 }\n",
      "p.pbtxt");
  EXPECT_EQ(plan.name, "t");
  ASSERT_TRUE(plan.budget.has_value());
  EXPECT_EQ(*plan.budget, 5000U);
  EXPECT_FALSE(plan.config.has_value());
  ASSERT_EQ(plan.products.size(), 2U);
  EXPECT_EQ(plan.products[0].ablations, std::vector<std::string>{"none"});
  EXPECT_EQ(plan.products[0].stresses, std::vector<std::string>{"clean"});
  EXPECT_EQ(plan.products[0].seeds, (std::vector<std::uint64_t>{4, 2}));

  // the last dimension varies fastest, products in order
  const std::vector<RunSpec> runs = ExpandPlan(plan);
  std::vector<std::string> ids;
  ids.reserve(runs.size());
  for (const RunSpec& r : runs) ids.push_back(r.Id());
  EXPECT_EQ(ids, (std::vector<std::string>{
                     "mapping/H1/shared/clean/seed4", "mapping/H1/shared/clean/seed2",
                     "mapping/H3/shared/clean/seed4", "mapping/H3/shared/clean/seed2",
                     "warehouse/H3/dcada-m1/noise/seed7", "warehouse/H3/dcada-m4/noise/seed7"}));
  EXPECT_EQ(runs[4].RelativeDir(), std::filesystem::path("runs/warehouse/H3/dcada-m1/noise/seed7"));
}

TEST(SweepPlanTest, ARunListedTwiceRunsOnce) {
  const Plan plan = LoadPlanText(
      "product { env: \"mapping\" level: \"H3\" method: [\"dcada\", \"shared\"] seed: [0, 1] }\n"
      "product { env: \"mapping\" level: \"H3\" method: \"dcada\" ablation: [\"none\", \"m1\"]\n"
      "          seed: [1, 2] }\n",
      "p.pbtxt");
  const std::vector<RunSpec> runs = ExpandPlan(plan);
  // 4 + 4, of which mapping/H3/dcada seed 1 again
  EXPECT_EQ(runs.size(), 7U);
  std::set<std::string> ids;
  for (const RunSpec& r : runs) ids.insert(r.Id());
  EXPECT_EQ(ids.size(), runs.size());
}

TEST(SweepPlanTest, ShippedPlansHaveTheSuitesOfSpec7) {
  // main: 3 environments x 4 levels x 5 methods x seeds 0-4
  const std::vector<RunSpec> main = ExpandPlan(Shipped("main.pbtxt"));
  EXPECT_EQ(main.size(), 300U);
  std::set<std::string> envs, levels, methods, stresses;
  for (const RunSpec& r : main) {
    envs.insert(r.env);
    levels.insert(r.level);
    methods.insert(r.method);
    stresses.insert(r.stress);
    EXPECT_EQ(r.ablation, "none");
    EXPECT_LE(r.seed, 4U);
  }
  EXPECT_EQ(envs.size(), 3U);
  EXPECT_EQ(levels.size(), 4U);
  EXPECT_EQ(methods.size(), 5U);
  EXPECT_EQ(stresses, std::set<std::string>{"clean"});

  // ablations: mapping and search_rescue, full dcada and its six ablations, seeds 0-4
  const std::vector<RunSpec> ablations = ExpandPlan(Shipped("h3_ablations.pbtxt"));
  EXPECT_EQ(ablations.size(), 2U * 7U * 5U);
  for (const RunSpec& r : ablations) {
    EXPECT_EQ(r.level, "H3");
    EXPECT_EQ(r.method, "dcada");
    EXPECT_NE(r.env, "warehouse");
  }

  // stress: 2 environments x 4 methods x 5 conditions x 5 seeds
  const std::vector<RunSpec> stress = ExpandPlan(Shipped("h3_stress.pbtxt"));
  EXPECT_EQ(stress.size(), 200U);
  for (const RunSpec& r : stress) {
    EXPECT_NE(r.method, "random_perturb");
    EXPECT_EQ(r.level, "H3");
  }

  // ten seeds: five more (5-9) of all methods in all environments, clean H3
  const std::vector<RunSpec> ten = ExpandPlan(Shipped("h3_ten_seed.pbtxt"));
  EXPECT_EQ(ten.size(), 75U);
  for (const RunSpec& r : ten) {
    EXPECT_GE(r.seed, 5U);
    EXPECT_LE(r.seed, 9U);
    EXPECT_EQ(r.stress, "clean");
  }

  // the full-method and clean runs of the targeted suites are the main sweep's directories
  std::set<std::string> main_ids;
  for (const RunSpec& r : main) main_ids.insert(r.Id());
  int shared_with_main = 0;
  for (const auto* suite : {&ablations, &stress, &ten}) {
    for (const RunSpec& r : *suite) shared_with_main += main_ids.count(r.Id()) > 0 ? 1 : 0;
  }
  EXPECT_EQ(shared_with_main, 2 * 5 + 2 * 4 * 5);
  for (const char* name :
       {"main.pbtxt", "h3_ablations.pbtxt", "h3_stress.pbtxt", "h3_ten_seed.pbtxt"}) {
    const Plan plan = Shipped(name);
    ASSERT_TRUE(plan.budget.has_value()) << name;
    EXPECT_EQ(*plan.budget, 200000U) << name;
  }
}

TEST(SweepPlanTest, ErrorsNameTheFileLineFieldAndAllowedValues) {
  EXPECT_EQ(ErrorOf("product {\n  env: [\"warehouse\", \"mapp\"]\n  level: \"H0\"\n"
                    "  method: \"dcada\"\n  seed: 0\n}\n"),
            "p.pbtxt:2:3: field 'product[0].env': unknown value 'mapp'; allowed: warehouse, "
            "search_rescue, mapping");
  // one value per line: the element's own line
  EXPECT_EQ(ErrorOf("product {\n  env: \"warehouse\"\n  env: \"mapp\"\n  level: \"H0\"\n"
                    "  method: \"dcada\"\n  seed: 0\n}\n"),
            "p.pbtxt:3:3: field 'product[0].env[1]': unknown value 'mapp'; allowed: warehouse, "
            "search_rescue, mapping");
  EXPECT_EQ(ErrorOf("product { env: \"mapping\" level: \"H0\" method: \"dcada\" seed: 0 }\n"
                    "product {\n  env: \"mapping\"\n  level: \"H0\"\n  method: \"dcada\"\n}\n"),
            "p.pbtxt:2:1: field 'product[1].seed': required field is missing; list at least one "
            "value");
  EXPECT_EQ(ErrorOf("product { env: \"mapping\" level: [\"H0\", \"H0\"] method: \"dcada\" "
                    "seed: 0 }\n"),
            "p.pbtxt:1:26: field 'product[0].level': duplicate value 'H0'");
  EXPECT_EQ(ErrorOf("product { env: \"mapping\" level: \"H0\" method: \"dcada\" seed: [1, 1] }\n"),
            "p.pbtxt:1:54: field 'product[0].seed': duplicate value 1");
  EXPECT_EQ(ErrorOf("product {\n  env: \"mapping\"\n  level: \"H3\"\n"
                    "  method: [\"dcada\", \"shared\"]\n  ablation: [\"m4\"]\n  seed: 0\n}\n"),
            "p.pbtxt:5:3: field 'product[0].ablation': ablation 'm4' applies to method 'dcada', "
            "not 'shared'; list that method in a product of its own");
  EXPECT_EQ(ErrorOf("product { env: \"mapping\" level: \"H0\" method: \"dcada\" stress: \"loud\" "
                    "seed: 0 }\n"),
            "p.pbtxt:1:54: field 'product[0].stress': unknown value 'loud'; allowed: clean, "
            "noise, dropout, delay, combined");
  EXPECT_EQ(ErrorOf("budget: 0\nproduct { env: \"mapping\" level: \"H0\" method: \"dcada\" "
                    "seed: 0 }\n"),
            "p.pbtxt:1:1: field 'budget': 0 is out of range; allowed 1..1000000000000");
  EXPECT_EQ(ErrorOf("name: \"empty\"\n"),
            "p.pbtxt: field 'product': no product block; a plan lists at least one");
  // syntax errors and unknown fields keep protobuf's text, with the place
  const std::string unknown =
      ErrorOf("product { envs: \"mapping\" level: \"H0\" method: \"dcada\" seed: 0 }\n");
  EXPECT_EQ(unknown.rfind("p.pbtxt:1:", 0), 0U) << unknown;
  EXPECT_NE(unknown.find("envs"), std::string::npos) << unknown;
  EXPECT_EQ(ErrorOf("budget 5\n").rfind("p.pbtxt:1:8:", 0), 0U);
}

TEST(SweepPlanTest, ConfigIsRelativeToThePlanFile) {
  TempDir tmp;
  const auto file = tmp.Write(
      "p.pbtxt",
      "config: \"short.pbtxt\"\nproduct { env: \"mapping\" level: \"H0\" method: \"dcada\" "
      "seed: 0 }\n");
  const Plan plan = LoadPlan(file);
  ASSERT_TRUE(plan.config.has_value());
  EXPECT_EQ(*plan.config, tmp.path() / "short.pbtxt");
  EXPECT_EQ(plan.source, file.string());
  EXPECT_NE(plan.text.find("short.pbtxt"), std::string::npos);
  EXPECT_NE(ConfigErrorOf([&] { LoadPlan(tmp.path() / "missing.pbtxt"); }).find("cannot read"),
            std::string::npos);
}

TEST(SweepPlanTest, ShardsPartitionTheRuns) {
  const Shard s = ParseShard("2/3");
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 3);
  for (const char* bad : {"0/2", "3/2", "1/0", "1", "a/b", "1/2/3", "-1/2", " 1/2", ""}) {
    EXPECT_THROW(ParseShard(bad), std::invalid_argument) << bad;
  }
  const std::vector<RunSpec> all = ExpandPlan(Shipped("main.pbtxt"));
  for (const int n : {1, 2, 7}) {
    std::multiset<std::string> seen;
    std::size_t total = 0;
    for (int k = 1; k <= n; ++k) {
      const std::vector<RunSpec> part = SelectShard(all, Shard{k, n});
      total += part.size();
      for (const RunSpec& r : part) seen.insert(r.Id());
      // run index mod N == K - 1, in order
      ASSERT_FALSE(part.empty());
      EXPECT_EQ(part.front(), all[static_cast<std::size_t>(k - 1)]);
    }
    EXPECT_EQ(total, all.size());
    std::set<std::string> unique(seen.begin(), seen.end());
    EXPECT_EQ(unique.size(), all.size()) << n;
  }
  EXPECT_EQ(SelectShard(all, Shard{2, 2}).size(), 150U);
}

}  // namespace
}  // namespace dcada::sweep
