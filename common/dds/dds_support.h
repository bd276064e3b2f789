#pragma once
// The thin layer over Cyclone DDS's C API that the three nodes share: errors, a participant in
// its own domain, QoS from a config profile, topics, writers and match counting (readers:
// sample_reader.h). No dcada protocol logic lives here.

#include <dds/dds.h>
#include <dds/ddsc/dds_statistics.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "common/config/transport.h"

namespace dcada::dds {

/// Throws std::runtime_error("<what>: <Cyclone's reason>") when ret is negative.
dds_return_t Check(dds_return_t ret, std::string_view what);

/// A DDS entity deleted on destruction (deleting a participant deletes its children: readers,
/// writers, topics, conditions and waitsets).
class Entity {
 public:
  Entity() = default;
  explicit Entity(dds_entity_t e) : e_(e) {}
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  Entity(Entity&& other) noexcept : e_(other.e_) { other.e_ = 0; }
  Entity& operator=(Entity&& other) noexcept;
  ~Entity() { Reset(); }
  void Reset();
  dds_entity_t get() const { return e_; }

 private:
  dds_entity_t e_ = 0;
};

using QosPtr = std::unique_ptr<dds_qos_t, void (*)(dds_qos_t*)>;

/// Every policy of the profile set explicitly (Cyclone's reader and writer defaults differ).
QosPtr MakeQos(const config::QosProfile& profile);
/// The fixed QoS of the control plane (ProcessStatus, RunControl): reliable, transient-local,
/// keep-last 1 per instance, so a late joiner still sees the latest state of every process;
/// automatic liveliness with `lease_s` (0: infinite), so a reader notices a writer's process
/// that stopped.
QosPtr ControlQos(double lease_s = 0);

/// The participant QoS of DDS Security identity `identity` of the security directory `dir`
/// (docs/SECURITY.md), after checking its files (a clear error naming the file); null (no
/// security) when `dir` is empty.
QosPtr SecurityQos(const std::filesystem::path& dir, const std::string& identity);

/// A domain created from a transport profile's XML with the run's domain id, and one
/// participant in it (with `qos`, e.g. SecurityQos, or none). Nothing else of the machine's DDS
/// configuration is used.
class Participant {
 public:
  Participant(std::uint32_t domain_id, std::string_view profile_xml,
              const dds_qos_t* qos = nullptr);
  dds_entity_t get() const { return participant_.get(); }
  /// Deletes the participant (and every reader, writer and topic of it), then the domain.
  void Reset();

 private:
  Entity domain_;
  Entity participant_;
};

/// Creates the topic `name` of the generated type `desc`.
dds_entity_t MakeTopic(dds_entity_t participant, const dds_topic_descriptor_t* desc,
                       const std::string& name);

/// What one writer sent, as the application and Cyclone count it.
struct WriterStats {
  std::string topic;
  std::uint64_t samples = 0;           ///< samples written
  std::uint64_t serialized_bytes = 0;  ///< their serialized payloads (encapsulation + CDR)
  std::uint64_t rexmit_bytes = 0;      ///< Cyclone's writer statistic: bytes retransmitted
  std::uint64_t throttle_count = 0;    ///< Cyclone's writer statistic: times the writer blocked
};

/// The serialized payload of a sample as it goes on the wire: the 4-byte encapsulation header
/// and the XCDR body padded to a multiple of 4 (Cyclone's own serializer sizes the body).
std::uint32_t SerializedPayloadSize(const dds_topic_descriptor_t* desc, const void* sample);

/// The instance handles of what `endpoint` matches now: the subscriptions of a writer
/// (`writer` true) or the publications of a reader.
std::vector<dds_instance_handle_t> MatchedHandles(dds_entity_t endpoint, bool writer);

class Writer {
 public:
  Writer(dds_entity_t participant, dds_entity_t topic, const dds_topic_descriptor_t* desc,
         const dds_qos_t* qos);
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;
  dds_entity_t get() const { return writer_.get(); }
  /// Throws on a transport error (a reliable writer blocked beyond max_blocking_ms included).
  void Write(const void* sample);
  /// Subscriptions matched now.
  std::uint32_t matched() const;
  /// Waits until every matched reader has acknowledged what was written.
  bool WaitForAcks(std::chrono::milliseconds timeout);
  std::uint64_t written() const { return written_; }
  /// Samples and bytes written so far and Cyclone's retransmit statistics now.
  WriterStats Stats() const;

 private:
  Entity writer_;
  const dds_topic_descriptor_t* desc_;
  std::string topic_;
  std::uint64_t written_ = 0;
  std::uint64_t serialized_bytes_ = 0;
  std::uint32_t fixed_size_ = 0;  ///< the payload size of a fixed-size type, once known
  dds_statistics* stats_ = nullptr;
};

}  // namespace dcada::dds
