#pragma once
// A reader without a listener: its read condition tells the node's waitset (NodeRunner) that
// samples wait, and TakeAll, on the node's own thread, takes every one of them.

#include <dds/dds.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>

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
  /// Takes every sample the reader holds, kBatch per dds_take, into the reader's own samples,
  /// which are reused (a sequence's buffer grows once, then no sample allocates), and calls
  /// on_sample for each valid one. Returns how many it handed over.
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
};

}  // namespace dcada::dds
