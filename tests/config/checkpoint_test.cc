// checkpoints: exact round trip, refusal of another environment's layout, corrupt files, and
// atomic writes
#include "common/config/checkpoint.h"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <string>

#include "tests/config/temp_dir.h"

namespace dcada::config {
namespace {

namespace fs = std::filesystem;
using sim::EnvKind;

nn::Policy RandomPolicy(EnvKind env, std::uint64_t seed) {
  nn::PolicyArch arch;
  arch.obs_dim = sim::ObsLayout::For(env).dim();
  return nn::Policy::Random(arch, seed);
}

CheckpointMeta SampleMeta(EnvKind env) {
  CheckpointMeta meta =
      MakeMeta(env, "dcada pretrain --env " + std::string(sim::EnvName(env)), 42, 123456);
  meta.git_revision = "0123abcd";
  meta.metrics = {{"mean_reward", -12.5}, {"success_rate", 0.25}, {"episodes", 250}};
  meta.notes = "unit test";
  return meta;
}

std::string ReadBytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string CheckpointErrorOf(const fs::path& file, EnvKind env) {
  try {
    LoadCheckpoint(file, env);
  } catch (const CheckpointError& e) {
    return e.what();
  }
  return "";
}

TEST(ConfigCheckpoint, MakeMetaDescribesTheLayout) {
  const CheckpointMeta meta = MakeMeta(EnvKind::kSearchRescue, "cmd", 1, 2);
  EXPECT_EQ(meta.env, "search_rescue");
  EXPECT_EQ(meta.layout, sim::ObsLayout::For(EnvKind::kSearchRescue).Describe());
  EXPECT_EQ(meta.layout_hash, sim::ObsLayout::For(EnvKind::kSearchRescue).Hash());
  ASSERT_EQ(meta.created_utc.size(), 20U);  // 2026-01-31T12:00:00Z
  EXPECT_EQ(meta.created_utc[10], 'T');
  EXPECT_EQ(meta.created_utc.back(), 'Z');
}

TEST(ConfigCheckpoint, RoundTripIsExact) {
  const test::TempDir dir;
  const fs::path file = dir.path() / "sub" / "mapping.pb";
  const nn::Policy policy = RandomPolicy(EnvKind::kMapping, 7);
  const CheckpointMeta meta = SampleMeta(EnvKind::kMapping);
  const std::vector<nn::NamedTensor> value = {{"v1.w", {2, 3}, {1, 2, 3, 4, 5, 6.5F}},
                                              {"v1.b", {2}, {-1.25F, 1e-7F}}};
  SaveCheckpoint(file, policy, meta, value);

  const LoadedCheckpoint loaded = LoadCheckpoint(file, EnvKind::kMapping);
  EXPECT_TRUE(loaded.policy == policy);
  EXPECT_EQ(loaded.policy.arch(), policy.arch());
  EXPECT_EQ(loaded.meta, meta);
  EXPECT_EQ(loaded.value, value);
  EXPECT_EQ(ReadCheckpointMeta(file), meta);

  // another policy differs, so the equality above means something
  EXPECT_FALSE(RandomPolicy(EnvKind::kMapping, 8) == policy);
}

TEST(ConfigCheckpoint, WithoutValueNetwork) {
  const test::TempDir dir;
  const fs::path file = dir.path() / "warehouse.pb";
  const nn::Policy policy = RandomPolicy(EnvKind::kWarehouse, 1);
  SaveCheckpoint(file, policy, SampleMeta(EnvKind::kWarehouse));
  const LoadedCheckpoint loaded = LoadCheckpoint(file, EnvKind::kWarehouse);
  EXPECT_TRUE(loaded.policy == policy);
  EXPECT_TRUE(loaded.value.empty());
}

TEST(ConfigCheckpoint, SameCheckpointSameBytes) {
  const test::TempDir dir;
  const nn::Policy policy = RandomPolicy(EnvKind::kMapping, 3);
  const CheckpointMeta meta = SampleMeta(EnvKind::kMapping);
  SaveCheckpoint(dir.path() / "a.pb", policy, meta);
  SaveCheckpoint(dir.path() / "b.pb", policy, meta);
  const std::string a = ReadBytes(dir.path() / "a.pb");
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, ReadBytes(dir.path() / "b.pb"));
}

TEST(ConfigCheckpoint, WrongEnvironmentNamesBothLayouts) {
  const test::TempDir dir;
  const fs::path file = dir.path() / "warehouse.pb";
  SaveCheckpoint(file, RandomPolicy(EnvKind::kWarehouse, 1), SampleMeta(EnvKind::kWarehouse));
  const std::string warehouse = sim::ObsLayout::For(EnvKind::kWarehouse).Describe();
  const std::string mapping = sim::ObsLayout::For(EnvKind::kMapping).Describe();
  EXPECT_EQ(CheckpointErrorOf(file, EnvKind::kMapping),
            file.string() + ": checkpoint is for environment 'warehouse' (layout " + warehouse +
                "; obs_dim 73) but 'mapping' expects layout " + mapping + "; obs_dim 70");
}

TEST(ConfigCheckpoint, CorruptFilesAreRefused) {
  const test::TempDir dir;
  const fs::path garbage = dir.Write("garbage.pb", "this is not a checkpoint");
  EXPECT_EQ(
      CheckpointErrorOf(garbage, EnvKind::kMapping),
      garbage.string() + ": corrupt checkpoint (not a valid dcada.schema.Checkpoint protobuf)");

  const fs::path good = dir.path() / "good.pb";
  SaveCheckpoint(good, RandomPolicy(EnvKind::kMapping, 2), SampleMeta(EnvKind::kMapping));
  const std::string bytes = ReadBytes(good);
  const fs::path truncated = dir.Write("truncated.pb", bytes.substr(0, bytes.size() / 2));
  EXPECT_THROW(LoadCheckpoint(truncated, EnvKind::kMapping), CheckpointError);

  // a valid protobuf of another kind: field 1 = "other"
  const fs::path other = dir.Write("other.pb", std::string("\x0a\x05other", 7));
  EXPECT_EQ(CheckpointErrorOf(other, EnvKind::kMapping),
            other.string() +
                ": not a dcada checkpoint: format 'other', expected "
                "'dcada.checkpoint.v1'");

  const fs::path missing = dir.path() / "missing.pb";
  EXPECT_EQ(CheckpointErrorOf(missing, EnvKind::kMapping),
            missing.string() + ": cannot read checkpoint: No such file or directory");
}

TEST(ConfigCheckpoint, AtomicWriteLeavesNoTemporaryFile) {
  const test::TempDir dir;
  const fs::path file = dir.path() / "mapping.pb";
  SaveCheckpoint(file, RandomPolicy(EnvKind::kMapping, 1), SampleMeta(EnvKind::kMapping));
  const nn::Policy second = RandomPolicy(EnvKind::kMapping, 2);
  SaveCheckpoint(file, second, SampleMeta(EnvKind::kMapping));  // replaces the first

  std::vector<fs::path> entries;
  for (const auto& entry : fs::directory_iterator(dir.path())) entries.push_back(entry.path());
  EXPECT_EQ(entries, std::vector<fs::path>{file});
  EXPECT_TRUE(LoadCheckpoint(file, EnvKind::kMapping).policy == second);
}

TEST(ConfigCheckpoint, SaveRefusesMetadataOfAnotherEnvironment) {
  const test::TempDir dir;
  const fs::path file = dir.path() / "bad.pb";
  EXPECT_THROW(
      SaveCheckpoint(file, RandomPolicy(EnvKind::kWarehouse, 1), SampleMeta(EnvKind::kMapping)),
      CheckpointError);
  EXPECT_FALSE(fs::exists(file));
  EXPECT_TRUE(fs::is_empty(dir.path()));
}

}  // namespace
}  // namespace dcada::config
