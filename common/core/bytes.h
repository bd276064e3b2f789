#pragma once
// A small binary record format for state snapshots (docs/FAULTS.md §Journal): little-endian
// fixed-width fields appended to a string, read back in the same order, with an FNV-1a
// checksum over the whole record so that a torn or altered file is an error, not a state.

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace dcada::core {

/// FNV-1a 64 of bytes.
std::uint64_t Fnv1a64(std::string_view bytes);

class ByteWriter {
 public:
  template <class T>
  void Put(T value) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* p = reinterpret_cast<const char*>(&value);
    out_.append(p, sizeof(T));
  }
  template <class T>
  void PutArray(const T* data, std::size_t n) {
    Put<std::uint64_t>(n);
    out_.append(reinterpret_cast<const char*>(data), n * sizeof(T));
  }
  template <class T>
  void PutVector(const std::vector<T>& v) {
    PutArray(v.data(), v.size());
  }
  /// The record with its checksum appended.
  std::string Finish() const;

 private:
  std::string out_;
};

/// Reads a record made by ByteWriter::Finish. The constructor checks the checksum; every read
/// past the end throws std::runtime_error naming `what` (e.g. the file).
class ByteReader {
 public:
  ByteReader(std::string_view record, std::string what);

  template <class T>
  T Get() {
    static_assert(std::is_trivially_copyable_v<T>);
    T value{};
    Need(sizeof(T));
    std::memcpy(&value, data_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return value;
  }
  /// An array of exactly `n` elements into `data`.
  template <class T>
  void GetArray(T* data, std::size_t n) {
    const auto stored = Get<std::uint64_t>();
    if (stored != n)
      Fail("an array of " + std::to_string(stored) + " where " + std::to_string(n) +
           " were expected");
    Need(n * sizeof(T));
    std::memcpy(data, data_.data() + pos_, n * sizeof(T));
    pos_ += n * sizeof(T);
  }
  template <class T>
  std::vector<T> GetVector(std::size_t max) {
    const auto n = Get<std::uint64_t>();
    if (n > max)
      Fail("an array of " + std::to_string(n) + " (at most " + std::to_string(max) + ")");
    Need(n * sizeof(T));
    std::vector<T> v(n);
    std::memcpy(v.data(), data_.data() + pos_, n * sizeof(T));
    pos_ += n * sizeof(T);
    return v;
  }
  /// Throws unless every byte was read.
  void ExpectEnd() const;
  [[noreturn]] void Fail(const std::string& why) const;

 private:
  void Need(std::size_t n) const;
  std::string_view data_;
  std::size_t pos_ = 0;
  std::string what_;
};

}  // namespace dcada::core
