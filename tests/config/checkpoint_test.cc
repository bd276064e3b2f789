// checkpoints: exact round trip, refusal of another environment's layout, corrupt files, and
// atomic writes
#include "common/config/checkpoint.h"

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <regex>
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

TEST(ConfigCheckpoint, TheWorldPresetIsRecordedAndChecked) {
  const test::TempDir dir;
  const fs::path paper = dir.path() / "paper.pb";
  const fs::path plain = dir.path() / "default.pb";
  const nn::Policy policy = RandomPolicy(EnvKind::kMapping, 3);
  CheckpointMeta meta = SampleMeta(EnvKind::kMapping);
  SaveCheckpoint(plain, policy, meta);
  meta.world = "paper";
  SaveCheckpoint(paper, policy, meta);
  EXPECT_EQ(ReadCheckpointMeta(paper).world, "paper");
  EXPECT_EQ(ReadCheckpointMeta(plain).world, "default");
  // the preset is covered by the content hash
  EXPECT_NE(LoadCheckpoint(paper, EnvKind::kMapping, "paper").content_sha256,
            LoadCheckpoint(plain, EnvKind::kMapping).content_sha256);
  const std::string layout = sim::ObsLayout::For(EnvKind::kMapping).Describe();
  EXPECT_EQ(CheckpointErrorOf(paper, EnvKind::kMapping),
            paper.string() + ": checkpoint was trained in world preset 'paper' (environment " +
                "'mapping', layout " + layout + ") but this run uses world 'default' " +
                "(environment 'mapping', layout " + layout +
                "); give --world paper or that world's checkpoint");
  try {
    LoadCheckpoint(plain, EnvKind::kMapping, "paper");
    ADD_FAILURE() << "a default-world checkpoint loaded into the paper world";
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("trained in world preset 'default'"), std::string::npos)
        << e.what();
  }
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

// the file's bytes with weight `index` of the first policy tensor replaced by `bits`; the weight's
// four bytes occur exactly once in the file
std::string ReplaceWeight(const std::string& bytes, const nn::Policy& policy, std::size_t index,
                          std::uint32_t bits) {
  const float old = policy.Tensors().front().data.at(index);
  std::string pattern(4, '\0');
  std::memcpy(pattern.data(), &old, 4);
  const std::size_t at = bytes.find(pattern);
  EXPECT_NE(at, std::string::npos);
  EXPECT_EQ(bytes.find(pattern, at + 1), std::string::npos) << "the weight's bytes are not unique";
  std::string changed = bytes;
  std::memcpy(changed.data() + at, &bits, 4);
  return changed;
}

TEST(ConfigCheckpoint, OneFlippedBitFailsTheContentHash) {
  const test::TempDir dir;
  const fs::path good = dir.path() / "good.pb";
  const nn::Policy policy = RandomPolicy(EnvKind::kMapping, 5);
  SaveCheckpoint(good, policy, SampleMeta(EnvKind::kMapping));
  const std::string bytes = ReadBytes(good);
  const float weight = policy.Tensors().front().data.at(5);
  const fs::path flipped = dir.Write(
      "flipped.pb", ReplaceWeight(bytes, policy, 5, std::bit_cast<std::uint32_t>(weight) ^ 1U));

  const std::string message = CheckpointErrorOf(flipped, EnvKind::kMapping);
  const std::regex form(
      "(.*): content hash does not match: expected ([0-9a-f]{12})\\.\\.\\., found "
      "([0-9a-f]{12})\\.\\.\\.; the file is corrupt or was changed after it was written");
  std::smatch m;
  ASSERT_TRUE(std::regex_match(message, m, form)) << message;
  EXPECT_EQ(m[1].str(), flipped.string());
  EXPECT_NE(m[2].str(), m[3].str());
  EXPECT_NE(bytes.find(m[2].str()), std::string::npos);  // the hash the file carries
  EXPECT_THROW(ReadCheckpointMeta(flipped), CheckpointError);
  EXPECT_NO_THROW(LoadCheckpoint(good, EnvKind::kMapping));
}

TEST(ConfigCheckpoint, NonFiniteWeightsAreNamed) {
  const test::TempDir dir;
  const fs::path good = dir.path() / "good.pb";
  const nn::Policy policy = RandomPolicy(EnvKind::kMapping, 6);
  SaveCheckpoint(good, policy, SampleMeta(EnvKind::kMapping));
  const std::string tensor = policy.Tensors().front().name;
  const std::string bytes = ReadBytes(good);
  const fs::path nan = dir.Write("nan.pb", ReplaceWeight(bytes, policy, 17, 0x7fc00000U));
  EXPECT_EQ(
      CheckpointErrorOf(nan, EnvKind::kMapping),
      nan.string() + ": policy tensor '" + tensor + "' has a non-finite value (nan) at index 17");
  const fs::path inf = dir.Write("inf.pb", ReplaceWeight(bytes, policy, 3, 0xff800000U));
  EXPECT_EQ(
      CheckpointErrorOf(inf, EnvKind::kMapping),
      inf.string() + ": policy tensor '" + tensor + "' has a non-finite value (-inf) at index 3");

  // nor can one be saved
  const fs::path refused = dir.path() / "refused.pb";
  const std::vector<nn::NamedTensor> value = {
      {"v.w", {2}, {1.0F, std::numeric_limits<float>::infinity()}}};
  try {
    SaveCheckpoint(refused, policy, SampleMeta(EnvKind::kMapping), value);
    ADD_FAILURE() << "saved a non-finite weight";
  } catch (const CheckpointError& e) {
    EXPECT_EQ(std::string(e.what()), refused.string() +
                                         ": cannot save: value network tensor 'v.w' has a "
                                         "non-finite value (inf) at index 1");
  }
  EXPECT_FALSE(fs::exists(refused));
}

TEST(ConfigCheckpoint, MissingContentHashIsAnErrorUntilRehashed) {
  const test::TempDir dir;
  const fs::path good = dir.path() / "good.pb";
  const nn::Policy policy = RandomPolicy(EnvKind::kMapping, 4);
  SaveCheckpoint(good, policy, SampleMeta(EnvKind::kMapping));
  const std::string bytes = ReadBytes(good);
  // deterministic serialization writes the hash (field 13, 64 characters) last
  const std::size_t field = 2 + 64;
  ASSERT_GT(bytes.size(), field);
  ASSERT_EQ(bytes.substr(bytes.size() - field, 2), std::string("\x6a\x40"));
  const fs::path old = dir.Write("old.pb", bytes.substr(0, bytes.size() - field));

  EXPECT_EQ(CheckpointErrorOf(old, EnvKind::kMapping),
            old.string() +
                ": checkpoint has no content hash (written before checkpoints carried one); if "
                "you trust the file, add it with `dcada checkpoint rehash " +
                old.string() + "`, or write a new one with `dcada pretrain`");
  EXPECT_TRUE(RehashCheckpoint(old));
  EXPECT_EQ(ReadBytes(old), bytes);  // exactly what SaveCheckpoint wrote
  EXPECT_TRUE(LoadCheckpoint(old, EnvKind::kMapping).policy == policy);
  EXPECT_FALSE(RehashCheckpoint(old));
  EXPECT_EQ(ReadBytes(old), bytes);

  // a hash that does not match is not replaced
  const float weight = policy.Tensors().front().data.at(9);
  const std::string changed =
      ReplaceWeight(bytes, policy, 9, std::bit_cast<std::uint32_t>(weight) ^ 0x100U);
  const fs::path bad = dir.Write("bad.pb", changed);
  EXPECT_THROW(RehashCheckpoint(bad), CheckpointError);
  EXPECT_EQ(ReadBytes(bad), changed);
}

}  // namespace
}  // namespace dcada::config
