#include "common/wire/ipv4_reassembly.h"

#include <algorithm>

namespace dcada::wire {

FragmentStats& FragmentStats::operator+=(const FragmentStats& o) {
  fragments += o.fragments;
  reassembled_datagrams += o.reassembled_datagrams;
  reassembled_fragments += o.reassembled_fragments;
  duplicate_fragments += o.duplicate_fragments;
  incomplete_datagrams += o.incomplete_datagrams;
  incomplete_fragments += o.incomplete_fragments;
  incomplete_bytes += o.incomplete_bytes;
  foreign_fragments += o.foreign_fragments;
  foreign_bytes += o.foreign_bytes;
  return *this;
}

void Ipv4Reassembler::Abandon(const Pending& p) {
  std::uint64_t bytes = 0;
  for (const auto& [offset, part] : p.parts) bytes += part.size();
  if (p.parts.count(0) == 0) {
    stats_.foreign_fragments += p.parts.size();
    stats_.foreign_bytes += bytes;
    return;
  }
  ++stats_.incomplete_datagrams;
  stats_.incomplete_fragments += p.parts.size();
  stats_.incomplete_bytes += bytes;
}

// the payload when the parts cover [0, total) without a hole
std::optional<std::vector<std::uint8_t>> Ipv4Reassembler::Assemble(const Pending& p) {
  if (!p.total) return std::nullopt;
  std::size_t covered = 0;
  for (const auto& [offset, bytes] : p.parts) {
    if (offset > covered) return std::nullopt;
    covered = std::max(covered, offset + bytes.size());
  }
  if (covered < *p.total) return std::nullopt;
  std::vector<std::uint8_t> out(*p.total);
  // in offset order; an overlap keeps the earlier fragment's bytes
  std::size_t filled = 0;
  for (const auto& [offset, bytes] : p.parts) {
    const std::size_t end = std::min(offset + bytes.size(), *p.total);
    if (end <= filled) continue;
    const std::size_t from = std::max(filled, offset);
    std::copy(bytes.begin() + static_cast<std::ptrdiff_t>(from - offset),
              bytes.begin() + static_cast<std::ptrdiff_t>(end - offset),
              out.begin() + static_cast<std::ptrdiff_t>(from));
    filled = end;
  }
  return out;
}

std::optional<std::vector<std::uint8_t>> Ipv4Reassembler::Add(double time_s,
                                                              const Ipv4View& fragment) {
  ++stats_.fragments;
  // give up datagrams older than the timeout (their identification may be reused)
  for (auto it = pending_.begin(); it != pending_.end();) {
    if (time_s - it->second.first_time_s > timeout_s_) {
      Abandon(it->second);
      it = pending_.erase(it);
    } else {
      ++it;
    }
  }
  const Key key{fragment.src, fragment.dst, fragment.id, fragment.protocol};
  auto [it, fresh] = pending_.try_emplace(key);
  Pending& p = it->second;
  if (fresh) p.first_time_s = time_s;
  if (p.parts.count(fragment.fragment_offset) != 0) {
    ++stats_.duplicate_fragments;
    return std::nullopt;
  }
  p.parts.emplace(fragment.fragment_offset,
                  std::vector<std::uint8_t>(fragment.payload.begin(), fragment.payload.end()));
  if (!fragment.more_fragments) p.total = fragment.fragment_offset + fragment.payload.size();
  auto whole = Assemble(p);
  if (!whole) return std::nullopt;
  ++stats_.reassembled_datagrams;
  stats_.reassembled_fragments += p.parts.size();
  pending_.erase(it);
  return whole;
}

void Ipv4Reassembler::Finish() {
  for (const auto& [key, p] : pending_) Abandon(p);
  pending_.clear();
}

}  // namespace dcada::wire
