#include "common/dds/sample_reader.h"

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <utility>

namespace dcada::dds {

SampleReader::SampleReader(dds_entity_t participant, dds_entity_t topic,
                           const dds_topic_descriptor_t* desc, const dds_qos_t* qos,
                           Callback on_sample)
    : desc_(desc),
      on_sample_(std::move(on_sample)),
      reader_(Check(dds_create_reader(participant, topic, qos, nullptr), "creating a reader")),
      condition_(Check(dds_create_readcondition(reader_.get(), DDS_ANY_STATE),
                       "creating a read condition")) {
  // zeroed samples of the generated type, owned here for the reader's life (a loan would
  // free the sequences' contents at every dds_return_loan)
  for (void*& s : samples_) s = dds_alloc(desc_->m_size);
  char name[256] = {0};
  if (dds_get_name(topic, name, sizeof name) >= 0) topic_ = name;
}

SampleReader::~SampleReader() {
  for (void* s : samples_) dds_sample_free(s, desc_, DDS_FREE_ALL);
}

std::size_t SampleReader::TakeAll() {
  std::size_t handed = 0;
  for (;;) {
    const dds_return_t n = dds_take(reader_.get(), samples_.data(), infos_.data(), kBatch, kBatch);
    if (n <= 0) break;
    for (int i = 0; i < n; ++i) {
      const dds_sample_info_t& info = infos_[static_cast<std::size_t>(i)];
      if (!Allowed(info.publication_handle)) {
        taken_ += handed;
        throw std::runtime_error(topic_ + ": a sample from " +
                                 DescribeMatched(reader_.get(), info.publication_handle, true) +
                                 ", which is not one of the run's writers (a foreign participant "
                                 "in the run's domain)");
      }
      if (!info.valid_data) continue;
      if (!locked_ && !deliver_before_lock_) continue;
      ++handed;
      on_sample_(samples_[static_cast<std::size_t>(i)]);
    }
    if (n < kBatch) break;
  }
  taken_ += handed;
  return handed;
}

std::uint32_t SampleReader::matched() const {
  dds_subscription_matched_status_t st{};
  if (dds_get_subscription_matched_status(reader_.get(), &st) < 0) return 0;
  return st.current_count;
}

void SampleReader::LockWriters(std::vector<dds_instance_handle_t> writers) {
  allowed_ = std::move(writers);
  std::sort(allowed_.begin(), allowed_.end());
  locked_ = true;
}

bool SampleReader::Allowed(dds_instance_handle_t writer) const {
  return !locked_ || std::binary_search(allowed_.begin(), allowed_.end(), writer);
}

namespace {

std::string GuidText(const dds_guid_t& g) {
  std::string s;
  char buf[4];
  for (std::size_t i = 0; i < sizeof g.v; ++i) {
    std::snprintf(buf, sizeof buf, "%02x", g.v[i]);
    s.append(buf);
    if (i % 4 == 3 && i + 1 < sizeof g.v) s.push_back(':');
  }
  return s;
}

// process name, pid and host of the participant `key`, from its discovery data
std::string ParticipantProcess(dds_entity_t endpoint, const dds_guid_t& key) {
  const dds_entity_t participant = dds_get_participant(endpoint);
  if (participant < 0) return {};
  const dds_entity_t reader =
      dds_create_reader(participant, DDS_BUILTIN_TOPIC_DCPSPARTICIPANT, nullptr, nullptr);
  if (reader < 0) return {};
  std::string what;
  std::array<void*, 32> samples{};
  std::array<dds_sample_info_t, 32> infos{};
  const dds_return_t n = dds_read(reader, samples.data(), infos.data(), samples.size(),
                                  static_cast<std::uint32_t>(samples.size()));
  for (std::size_t i = 0; i < static_cast<std::size_t>(std::max(n, 0)); ++i) {
    const auto* p = static_cast<const dds_builtintopic_participant_t*>(samples[i]);
    if (!infos[i].valid_data || std::memcmp(p->key.v, key.v, sizeof key.v) != 0) continue;
    const auto prop = [&](const char* name) {
      char* value = nullptr;
      std::string v;
      if (dds_qget_prop(p->qos, name, &value) && value != nullptr) v = value;
      dds_free(value);
      return v;
    };
    const std::string process = prop("__ProcessName"), pid = prop("__Pid"),
                      host = prop("__Hostname");
    if (!process.empty()) what.append("process ").append(process);
    if (!pid.empty()) what.append(what.empty() ? "" : ", ").append("pid ").append(pid);
    if (!host.empty()) what.append(what.empty() ? "" : ", ").append("host ").append(host);
  }
  if (n > 0) dds_return_loan(reader, samples.data(), n);
  dds_delete(reader);
  return what;
}

}  // namespace

std::string DescribeMatched(dds_entity_t endpoint, dds_instance_handle_t handle, bool publication) {
  dds_builtintopic_endpoint_t* e = publication
                                       ? dds_get_matched_publication_data(endpoint, handle)
                                       : dds_get_matched_subscription_data(endpoint, handle);
  const char* kind = publication ? "writer" : "reader";
  if (e == nullptr) return std::string("an unknown ") + kind;
  std::string s = std::string(kind) + " " + GuidText(e->key) + " of participant " +
                  GuidText(e->participant_key);
  const std::string process = ParticipantProcess(endpoint, e->participant_key);
  if (!process.empty()) s.append(" (").append(process).append(")");
  dds_builtintopic_free_endpoint(e);
  return s;
}

}  // namespace dcada::dds
