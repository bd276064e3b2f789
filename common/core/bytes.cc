#include "common/core/bytes.h"

namespace dcada::core {

std::uint64_t Fnv1a64(std::string_view bytes) {
  std::uint64_t h = 14695981039346656037ULL;
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ULL;
  }
  return h;
}

std::string ByteWriter::Finish() const {
  std::string record = out_;
  const std::uint64_t sum = Fnv1a64(out_);
  record.append(reinterpret_cast<const char*>(&sum), sizeof sum);
  return record;
}

ByteReader::ByteReader(std::string_view record, std::string what) : what_(std::move(what)) {
  if (record.size() < sizeof(std::uint64_t)) Fail("too short to be a record");
  data_ = record.substr(0, record.size() - sizeof(std::uint64_t));
  std::uint64_t sum = 0;
  std::memcpy(&sum, record.data() + data_.size(), sizeof sum);
  if (sum != Fnv1a64(data_)) Fail("checksum mismatch (a torn or altered file)");
}

void ByteReader::Need(std::size_t n) const {
  if (n > data_.size() - pos_) Fail("ends early");
}

void ByteReader::ExpectEnd() const {
  if (pos_ != data_.size()) Fail("has " + std::to_string(data_.size() - pos_) + " extra bytes");
}

void ByteReader::Fail(const std::string& why) const {
  throw std::runtime_error(what_ + ": " + why);
}

}  // namespace dcada::core
