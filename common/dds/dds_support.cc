#include "common/dds/dds_support.h"

#include <dds/ddsi/ddsi_cdrstream.h>

#include <stdexcept>

#include "common/security/pki.h"

namespace dcada::dds {
namespace {

dds_duration_t Ms(double ms) { return static_cast<dds_duration_t>(ms * 1e6); }

}  // namespace

dds_return_t Check(dds_return_t ret, std::string_view what) {
  if (ret >= 0) return ret;
  std::string msg(what);
  msg.append(": ").append(dds_strretcode(ret));
  throw std::runtime_error(msg);
}

Entity& Entity::operator=(Entity&& other) noexcept {
  if (this != &other) {
    Reset();
    e_ = other.e_;
    other.e_ = 0;
  }
  return *this;
}

void Entity::Reset() {
  if (e_ > 0) dds_delete(e_);
  e_ = 0;
}

QosPtr MakeQos(const config::QosProfile& p) {
  QosPtr q(dds_create_qos(), dds_delete_qos);
  if (p.reliability == config::Reliability::kReliable) {
    dds_qset_reliability(q.get(), DDS_RELIABILITY_RELIABLE, Ms(p.max_blocking_ms));
  } else {
    dds_qset_reliability(q.get(), DDS_RELIABILITY_BEST_EFFORT, 0);
  }
  if (p.history_depth == 0) {
    dds_qset_history(q.get(), DDS_HISTORY_KEEP_ALL, 0);
  } else {
    dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, p.history_depth);
  }
  dds_qset_durability(q.get(), p.durability == config::Durability::kVolatile
                                   ? DDS_DURABILITY_VOLATILE
                                   : DDS_DURABILITY_TRANSIENT_LOCAL);
  // 0 means "none": a zero deadline has crashed Cyclone (upstream issue 1609)
  dds_qset_deadline(q.get(), p.deadline_ms > 0.0 ? Ms(p.deadline_ms) : DDS_INFINITY);
  dds_qset_liveliness(q.get(), DDS_LIVELINESS_AUTOMATIC,
                      p.liveliness_lease_ms > 0.0 ? Ms(p.liveliness_lease_ms) : DDS_INFINITY);
  dds_qset_latency_budget(q.get(), Ms(p.latency_budget_ms));
  dds_qset_destination_order(q.get(), DDS_DESTINATIONORDER_BY_RECEPTION_TIMESTAMP);
  dds_qset_ownership(q.get(), DDS_OWNERSHIP_SHARED);
  // no node reads what it writes itself (the coordinator both writes and reads ProcessStatus)
  dds_qset_ignorelocal(q.get(), DDS_IGNORELOCAL_PARTICIPANT);
  return q;
}

QosPtr ControlQos(double lease_s) {
  config::QosProfile p;
  p.liveliness_lease_ms = lease_s * 1000.0;
  p.reliability = config::Reliability::kReliable;
  p.history_depth = 1;
  p.durability = config::Durability::kTransientLocal;
  p.max_blocking_ms = 1000;
  return MakeQos(p);
}

QosPtr SecurityQos(const std::filesystem::path& dir, const std::string& identity) {
  QosPtr q(nullptr, dds_delete_qos);
  if (dir.empty()) return q;
  security::CheckIdentity(dir, identity);
  q.reset(dds_create_qos());
  for (const auto& [name, value] : security::ParticipantProperties(dir, identity)) {
    dds_qset_prop(q.get(), name.c_str(), value.c_str());
  }
  return q;
}

Participant::Participant(std::uint32_t domain_id, std::string_view profile_xml,
                         const dds_qos_t* qos) {
  const std::string xml(profile_xml);
  domain_ = Entity(Check(dds_create_domain(domain_id, xml.c_str()),
                         "creating the DDS domain (Cyclone's log above says what in its "
                         "configuration it rejected: an interface not on this host, a bad file)"));
  const dds_entity_t p = dds_create_participant(domain_id, qos, nullptr);
  if (p < 0 && qos != nullptr) {
    throw std::runtime_error(std::string("creating the DDS participant with DDS Security: ") +
                             dds_strretcode(p) +
                             " (the security files were checked; see the log above for what "
                             "Cyclone's security plugins report)");
  }
  participant_ = Entity(Check(p, "creating the DDS participant"));
}

void Participant::Reset() {
  participant_.Reset();
  domain_.Reset();
}

dds_entity_t MakeTopic(dds_entity_t participant, const dds_topic_descriptor_t* desc,
                       const std::string& name) {
  return Check(dds_create_topic(participant, desc, name.c_str(), nullptr, nullptr),
               "creating topic " + name);
}

std::uint32_t SerializedPayloadSize(const dds_topic_descriptor_t* desc, const void* sample) {
  dds_ostream_t os;
  dds_ostream_init(&os, 0, dds_stream_minimum_xcdr_version(desc->m_ops));
  dds_stream_write(&os, static_cast<const char*>(sample), desc->m_ops);
  const std::uint32_t body = os.m_index;
  dds_ostream_fini(&os);
  constexpr std::uint32_t kEncapsulation = 4;
  return kEncapsulation + ((body + 3U) & ~3U);
}

Writer::Writer(dds_entity_t participant, dds_entity_t topic, const dds_topic_descriptor_t* desc,
               const dds_qos_t* qos)
    : writer_(Check(dds_create_writer(participant, topic, qos, nullptr), "creating a writer")),
      desc_(desc) {
  char name[256] = {0};
  if (dds_get_name(topic, name, sizeof name) >= 0) topic_ = name;
  stats_ = dds_create_statistics(writer_.get());  // null where Cyclone has none: counted as 0
}

Writer::~Writer() {
  if (stats_ != nullptr) dds_delete_statistics(stats_);
}

void Writer::Write(const void* sample) {
  Check(dds_write(writer_.get(), sample), "writing a sample");
  ++written_;
  if (fixed_size_ != 0) {
    serialized_bytes_ += fixed_size_;
    return;
  }
  const std::uint32_t size = SerializedPayloadSize(desc_, sample);
  serialized_bytes_ += size;
  if ((desc_->m_flagset & DDS_TOPIC_FIXED_SIZE) != 0) fixed_size_ = size;
}

WriterStats Writer::Stats() const {
  WriterStats s;
  s.topic = topic_;
  s.samples = written_;
  s.serialized_bytes = serialized_bytes_;
  if (stats_ != nullptr && dds_refresh_statistics(stats_) == DDS_RETCODE_OK) {
    if (const dds_stat_keyvalue* kv = dds_lookup_statistic(stats_, "rexmit_bytes")) {
      s.rexmit_bytes = kv->kind == DDS_STAT_KIND_UINT32 ? kv->u.u32 : kv->u.u64;
    }
    if (const dds_stat_keyvalue* kv = dds_lookup_statistic(stats_, "throttle_count")) {
      s.throttle_count = kv->kind == DDS_STAT_KIND_UINT32 ? kv->u.u32 : kv->u.u64;
    }
  }
  return s;
}

std::uint32_t Writer::matched() const {
  dds_publication_matched_status_t st{};
  if (dds_get_publication_matched_status(writer_.get(), &st) < 0) return 0;
  return st.current_count;
}

std::vector<dds_instance_handle_t> MatchedHandles(dds_entity_t endpoint, bool writer) {
  std::vector<dds_instance_handle_t> handles(16);
  for (;;) {
    const dds_return_t n =
        writer ? dds_get_matched_subscriptions(endpoint, handles.data(), handles.size())
               : dds_get_matched_publications(endpoint, handles.data(), handles.size());
    if (n < 0) return {};
    if (static_cast<std::size_t>(n) <= handles.size()) {
      handles.resize(static_cast<std::size_t>(n));
      return handles;
    }
    handles.resize(static_cast<std::size_t>(n));
  }
}

bool Writer::WaitForAcks(std::chrono::milliseconds timeout) {
  return dds_wait_for_acks(writer_.get(), DDS_MSECS(timeout.count())) == DDS_RETCODE_OK;
}

}  // namespace dcada::dds
