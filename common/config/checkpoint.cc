#include "common/config/checkpoint.h"

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>

#include <bit>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "common/core/atomic_file.h"
#include "common/core/build_info.h"
#include "common/schema/checkpoint.pb.h"
#include "common/security/pki.h"

namespace dcada::config {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void Fail(const fs::path& file, const std::string& problem) {
  throw CheckpointError(file.string() + ": " + problem);
}

std::string Errno() { return std::strerror(errno); }

void TensorToProto(const nn::NamedTensor& t, schema::Tensor* p) {
  p->set_name(t.name);
  for (const int d : t.shape) p->add_shape(d);
  p->mutable_data()->Add(t.data.begin(), t.data.end());
}

nn::NamedTensor TensorFromProto(const fs::path& file, const schema::Tensor& p) {
  nn::NamedTensor t{
      p.name(), {p.shape().begin(), p.shape().end()}, {p.data().begin(), p.data().end()}};
  std::size_t count = 1;
  std::string shape;
  for (const int d : t.shape) {
    if (d < 0) Fail(file, "tensor '" + t.name + "' has a negative dimension");
    count *= static_cast<std::size_t>(d);
    shape += (shape.empty() ? "" : ", ") + std::to_string(d);
  }
  if (count != t.data.size()) {
    Fail(file, "tensor '" + t.name + "' has " + std::to_string(t.data.size()) +
                   " values for shape [" + shape + "]; the file is corrupt");
  }
  return t;
}

void MetaToProto(const CheckpointMeta& meta, schema::Checkpoint* c) {
  c->set_env(meta.env);
  if (meta.world != "default") c->set_world(meta.world);
  c->set_layout(meta.layout);
  c->set_layout_hash(meta.layout_hash);
  schema::Provenance* p = c->mutable_provenance();
  p->set_command(meta.command);
  p->set_seed(meta.seed);
  p->set_steps(meta.steps);
  p->set_git_revision(meta.git_revision);
  p->set_created_utc(meta.created_utc);
  for (const auto& [name, value] : meta.metrics) (*p->mutable_metrics())[name] = value;
  p->set_notes(meta.notes);
}

CheckpointMeta MetaFromProto(const schema::Checkpoint& c) {
  const schema::Provenance& p = c.provenance();
  CheckpointMeta meta;
  meta.env = c.env();
  meta.world = c.has_world() ? c.world() : "default";
  meta.layout = c.layout();
  meta.layout_hash = c.layout_hash();
  meta.command = p.command();
  meta.seed = p.seed();
  meta.steps = p.steps();
  meta.git_revision = p.git_revision();
  meta.created_utc = p.created_utc();
  meta.metrics.insert(p.metrics().begin(), p.metrics().end());
  meta.notes = p.notes();
  return meta;
}

// The canonical bytes that the content hash covers (docs/CONFIG.md §Checkpoints): every field
// but content_sha256, in a fixed order, integers and floats little-endian, a string as its
// uint32 length and its bytes, metrics sorted by name.
class Canonical {
 public:
  void U32(std::uint32_t v) { Bytes(v, 4); }
  void U64(std::uint64_t v) { Bytes(v, 8); }
  void I32(std::int32_t v) { U32(static_cast<std::uint32_t>(v)); }
  void F32(float v) { U32(std::bit_cast<std::uint32_t>(v)); }
  void F64(double v) { U64(std::bit_cast<std::uint64_t>(v)); }
  void Str(const std::string& v) {
    U32(static_cast<std::uint32_t>(v.size()));
    bytes_ += v;
  }
  void Tensors(const google::protobuf::RepeatedPtrField<schema::Tensor>& tensors) {
    U32(static_cast<std::uint32_t>(tensors.size()));
    for (const schema::Tensor& t : tensors) {
      Str(t.name());
      U32(static_cast<std::uint32_t>(t.shape_size()));
      for (const int d : t.shape()) I32(d);
      U32(static_cast<std::uint32_t>(t.data_size()));
      for (const float x : t.data()) F32(x);
    }
  }
  const std::string& bytes() const { return bytes_; }

 private:
  void Bytes(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) bytes_ += static_cast<char>((v >> (8 * i)) & 0xffU);
  }
  std::string bytes_;
};

std::string ContentSha256(const schema::Checkpoint& c) {
  Canonical b;
  b.Str(c.format());
  b.Str(c.env());
  b.Str(c.layout());
  b.U64(c.layout_hash());
  b.I32(c.obs_dim());
  b.I32(c.hidden());
  b.I32(c.action_dim());
  b.F32(c.log_std_min());
  b.F32(c.log_std_max());
  b.Tensors(c.policy());
  b.Tensors(c.value());
  const schema::Provenance& p = c.provenance();
  b.Str(p.command());
  b.U64(p.seed());
  b.U64(p.steps());
  b.Str(p.git_revision());
  b.Str(p.created_utc());
  const std::map<std::string, double> metrics(p.metrics().begin(), p.metrics().end());
  b.U32(static_cast<std::uint32_t>(metrics.size()));
  for (const auto& [name, value] : metrics) {
    b.Str(name);
    b.F64(value);
  }
  // only when present (after the metrics, before the notes), so that older files keep their hash
  if (c.has_world()) b.Str(c.world());
  b.Str(p.notes());
  return security::Sha256Hex(b.bytes());
}

// "nan", "inf" or "-inf"
std::string NonFiniteName(float x) {
  if (std::isnan(x)) return "nan";
  return x > 0 ? "inf" : "-inf";
}

// every weight is finite; names the first that is not
void CheckFinite(const std::string& where,
                 const google::protobuf::RepeatedPtrField<schema::Tensor>& tensors) {
  for (const schema::Tensor& t : tensors) {
    for (int i = 0; i < t.data_size(); ++i) {
      if (!std::isfinite(t.data(i))) {
        throw CheckpointError(where + "tensor '" + t.name() + "' has a non-finite value (" +
                              NonFiniteName(t.data(i)) + ") at index " + std::to_string(i));
      }
    }
  }
}

// the content hash is there and matches; every weight is finite
void CheckContent(const fs::path& file, const schema::Checkpoint& c) {
  const std::string where = file.string() + ": ";
  CheckFinite(where + "policy ", c.policy());
  CheckFinite(where + "value network ", c.value());
  if (!c.has_content_sha256()) {
    Fail(file,
         "checkpoint has no content hash (written before checkpoints carried one); if you "
         "trust the file, add it with `dcada checkpoint rehash " +
             file.string() + "`, or write a new one with `dcada pretrain`");
  }
  const std::string found = ContentSha256(c);
  if (found != c.content_sha256()) {
    constexpr std::size_t kShown = 12;
    Fail(file, "content hash does not match: expected " + c.content_sha256().substr(0, kShown) +
                   "..., found " + found.substr(0, kShown) +
                   "...; the file is corrupt or was changed after it was written");
  }
}

// deterministic bytes: the same checkpoint always serialises the same way
std::string Serialize(const fs::path& file, const schema::Checkpoint& c) {
  std::string bytes;
  {
    google::protobuf::io::StringOutputStream stream(&bytes);
    google::protobuf::io::CodedOutputStream coded(&stream);
    coded.SetSerializationDeterministic(true);
    if (!c.SerializeToCodedStream(&coded)) Fail(file, "cannot serialise checkpoint");
  }
  return bytes;
}

void WriteBytes(const fs::path& file, const std::string& bytes) {
  try {
    core::WriteFileAtomic(file, bytes);
  } catch (const std::runtime_error& e) {
    throw CheckpointError(std::string("cannot save checkpoint: ") + e.what());
  }
}

// the file parsed and its format checked, its content not yet
schema::Checkpoint ReadUncheckedProto(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) Fail(file, "cannot read checkpoint: " + Errno());
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (in.bad()) Fail(file, "cannot read checkpoint");
  schema::Checkpoint c;
  if (!c.ParseFromString(bytes.str())) {
    Fail(file, "corrupt checkpoint (not a valid dcada.schema.Checkpoint protobuf)");
  }
  if (c.format() != kCheckpointFormat) {
    Fail(file, "not a dcada checkpoint: format '" + c.format() + "', expected '" +
                   std::string(kCheckpointFormat) + "'");
  }
  return c;
}

schema::Checkpoint ReadProto(const fs::path& file) {
  schema::Checkpoint c = ReadUncheckedProto(file);
  CheckContent(file, c);
  return c;
}

}  // namespace

CheckpointMeta MakeMeta(sim::EnvKind env, std::string command, std::uint64_t seed,
                        std::uint64_t steps, std::string_view world) {
  const sim::ObsLayout layout = sim::ObsLayout::For(env);
  CheckpointMeta meta;
  meta.env = std::string(sim::EnvName(env));
  meta.world = std::string(world);
  meta.layout = layout.Describe();
  meta.layout_hash = layout.Hash();
  meta.command = std::move(command);
  meta.seed = seed;
  meta.steps = steps;
  meta.created_utc = core::UtcNow();
  meta.git_revision = core::GitRevision();
  return meta;
}

void SaveCheckpoint(const fs::path& file, const nn::Policy& policy, const CheckpointMeta& meta,
                    const std::vector<nn::NamedTensor>& value) {
  // the metadata must describe the policy's environment exactly
  sim::EnvKind kind = sim::EnvKind::kMapping;
  if (!sim::ParseEnvName(meta.env, &kind)) {
    Fail(file, "cannot save: unknown environment '" + meta.env + "'");
  }
  const sim::ObsLayout layout = sim::ObsLayout::For(kind);
  const nn::PolicyArch& arch = policy.arch();
  if (meta.layout != layout.Describe() || meta.layout_hash != layout.Hash() ||
      arch.obs_dim != layout.dim()) {
    Fail(file, "cannot save: metadata (layout " + meta.layout + ") and policy (obs_dim " +
                   std::to_string(arch.obs_dim) + ") do not match environment '" + meta.env +
                   "' (layout " + layout.Describe() + "; obs_dim " + std::to_string(layout.dim()) +
                   ")");
  }

  schema::Checkpoint c;
  c.set_format(std::string(kCheckpointFormat));
  MetaToProto(meta, &c);
  c.set_obs_dim(arch.obs_dim);
  c.set_hidden(arch.hidden);
  c.set_action_dim(arch.action_dim);
  c.set_log_std_min(arch.log_std_min);
  c.set_log_std_max(arch.log_std_max);
  for (const nn::NamedTensor& t : policy.Tensors()) TensorToProto(t, c.add_policy());
  for (const nn::NamedTensor& t : value) TensorToProto(t, c.add_value());
  const std::string cannot = file.string() + ": cannot save: ";
  CheckFinite(cannot + "policy ", c.policy());
  CheckFinite(cannot + "value network ", c.value());
  c.set_content_sha256(ContentSha256(c));
  WriteBytes(file, Serialize(file, c));
}

bool RehashCheckpoint(const fs::path& file) {
  schema::Checkpoint c = ReadUncheckedProto(file);
  if (c.has_content_sha256()) {
    CheckContent(file, c);  // a hash that does not match stays an error
    return false;
  }
  CheckFinite(file.string() + ": policy ", c.policy());
  CheckFinite(file.string() + ": value network ", c.value());
  c.set_content_sha256(ContentSha256(c));
  WriteBytes(file, Serialize(file, c));
  return true;
}

LoadedCheckpoint LoadCheckpoint(const fs::path& file, sim::EnvKind expected_env,
                                std::string_view expected_world) {
  const schema::Checkpoint c = ReadProto(file);
  const std::string world = c.has_world() ? c.world() : "default";
  if (world != expected_world) {
    Fail(file, "checkpoint was trained in world preset '" + world + "' (environment '" + c.env() +
                   "', layout " + c.layout() + ") but this run uses world '" +
                   std::string(expected_world) + "' (environment '" +
                   std::string(sim::EnvName(expected_env)) + "', layout " +
                   sim::ObsLayout::For(expected_env).Describe() + "); give --world " + world +
                   " or that world's checkpoint");
  }
  const sim::ObsLayout expected = sim::ObsLayout::For(expected_env);
  const std::string expected_name(sim::EnvName(expected_env));
  if (c.env() != expected_name || c.layout() != expected.Describe() ||
      c.obs_dim() != expected.dim()) {
    Fail(file, "checkpoint is for environment '" + c.env() + "' (layout " + c.layout() +
                   "; obs_dim " + std::to_string(c.obs_dim()) + ") but '" + expected_name +
                   "' expects layout " + expected.Describe() + "; obs_dim " +
                   std::to_string(expected.dim()));
  }
  if (c.layout_hash() != expected.Hash()) {
    Fail(file, "layout hash " + std::to_string(c.layout_hash()) + " does not match " +
                   std::to_string(expected.Hash()) + " of layout " + expected.Describe() +
                   "; the file is corrupt");
  }

  if (c.action_dim() != sim::kActionDim) {
    Fail(file, "policy has action_dim " + std::to_string(c.action_dim()) + "; the robots need " +
                   std::to_string(sim::kActionDim));
  }
  nn::PolicyArch arch;
  arch.obs_dim = c.obs_dim();
  arch.hidden = c.hidden();
  arch.action_dim = c.action_dim();
  arch.log_std_min = c.log_std_min();
  arch.log_std_max = c.log_std_max();
  std::vector<nn::NamedTensor> policy_tensors;
  for (const schema::Tensor& t : c.policy()) policy_tensors.push_back(TensorFromProto(file, t));
  std::vector<nn::NamedTensor> value;
  for (const schema::Tensor& t : c.value()) value.push_back(TensorFromProto(file, t));
  try {
    return LoadedCheckpoint{nn::Policy::FromTensors(arch, policy_tensors), MetaFromProto(c),
                            std::move(value), c.content_sha256()};
  } catch (const std::invalid_argument& e) {
    Fail(file, std::string("policy does not match its architecture: ") + e.what());
  }
}

CheckpointMeta ReadCheckpointMeta(const fs::path& file) { return MetaFromProto(ReadProto(file)); }

}  // namespace dcada::config
