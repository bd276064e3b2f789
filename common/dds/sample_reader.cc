#include "common/dds/sample_reader.h"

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
      if (!infos_[static_cast<std::size_t>(i)].valid_data) continue;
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

}  // namespace dcada::dds
