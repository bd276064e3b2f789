#include "common/config/checkpoint.h"

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "common/core/atomic_file.h"
#include "common/core/build_info.h"
#include "common/schema/checkpoint.pb.h"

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

schema::Checkpoint ReadProto(const fs::path& file) {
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

}  // namespace

CheckpointMeta MakeMeta(sim::EnvKind env, std::string command, std::uint64_t seed,
                        std::uint64_t steps) {
  const sim::ObsLayout layout = sim::ObsLayout::For(env);
  CheckpointMeta meta;
  meta.env = std::string(sim::EnvName(env));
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

  // deterministic bytes: the same checkpoint always serialises the same way
  std::string bytes;
  {
    google::protobuf::io::StringOutputStream stream(&bytes);
    google::protobuf::io::CodedOutputStream coded(&stream);
    coded.SetSerializationDeterministic(true);
    if (!c.SerializeToCodedStream(&coded)) Fail(file, "cannot serialise checkpoint");
  }
  try {
    core::WriteFileAtomic(file, bytes);
  } catch (const std::runtime_error& e) {
    throw CheckpointError(std::string("cannot save checkpoint: ") + e.what());
  }
}

LoadedCheckpoint LoadCheckpoint(const fs::path& file, sim::EnvKind expected_env) {
  const schema::Checkpoint c = ReadProto(file);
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
                            std::move(value)};
  } catch (const std::invalid_argument& e) {
    Fail(file, std::string("policy does not match its architecture: ") + e.what());
  }
}

CheckpointMeta ReadCheckpointMeta(const fs::path& file) { return MetaFromProto(ReadProto(file)); }

}  // namespace dcada::config
