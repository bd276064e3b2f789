#pragma once
// A reader without a listener: its read condition tells the node's waitset (NodeRunner) that
// samples wait, and TakeAll, on the node's own thread, takes every one of them.

#include <dds/dds.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "common/dds/dds_support.h"

namespace dcada::dds {

class SampleReader {
 public:
  using Callback = std::function<void(const void* sample)>;
  /// `desc` is the topic's generated type; on_sample gets each valid sample as that C type.
  SampleReader(dds_entity_t participant, dds_entity_t topic, const dds_topic_descriptor_t* desc,
               const dds_qos_t* qos, Callback on_sample);
  ~SampleReader();
  SampleReader(const SampleReader&) = delete;
  SampleReader& operator=(const SampleReader&) = delete;

  dds_entity_t get() const { return reader_.get(); }
  /// Triggered while the reader holds any sample (valid or not): attach it to a waitset.
  dds_entity_t condition() const { return condition_.get(); }
  /// Publications matched now.
  std::uint32_t matched() const;
  /// From now on only `writers` (publication handles) may deliver: a sample of any other writer
  /// (a participant that joined later) is not handed over, and TakeAll throws naming the topic
  /// and the writer (docs/SECURITY.md §Checked senders). Before, samples are handed over only
  /// with deliver_before_lock (the default; the nodes turn it off for every reader but the
  /// coordinator's process statuses: the run sends a node nothing before its peers are
  /// checked), else dropped.
  void LockWriters(std::vector<dds_instance_handle_t> writers);
  void set_deliver_before_lock(bool deliver) { deliver_before_lock_ = deliver; }
  const std::string& topic() const { return topic_; }
  /// Takes every sample the reader holds, kBatch per dds_take, into the reader's own samples,
  /// which are reused (a sequence's buffer grows once, then no sample allocates), and calls
  /// on_sample for each valid one of an allowed writer. Returns how many it handed over; throws
  /// std::runtime_error on a sample of a writer that is not allowed.
  std::size_t TakeAll();
  std::uint64_t taken() const { return taken_; }

  static constexpr int kBatch = 16;

 private:
  const dds_topic_descriptor_t* desc_;
  Callback on_sample_;
  Entity reader_;
  Entity condition_;
  std::array<void*, kBatch> samples_{};
  std::array<dds_sample_info_t, kBatch> infos_{};
  std::uint64_t taken_ = 0;
  std::string topic_;
  bool locked_ = false;
  bool deliver_before_lock_ = true;
  std::vector<dds_instance_handle_t> allowed_;
  /// Whether `writer` may deliver (always, before LockWriters).
  bool Allowed(dds_instance_handle_t writer) const;
};

/// "writer <GUID> of participant <GUID> (process <name>, pid <pid>, host <host>)" for a matched
/// publication (`publication` true) or subscription of `endpoint`, from the discovery data of
/// Cyclone (its participant properties __ProcessName, __Pid, __Hostname, where present).
std::string DescribeMatched(dds_entity_t endpoint, dds_instance_handle_t handle, bool publication);

}  // namespace dcada::dds
