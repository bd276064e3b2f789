#include "tests/wire/pcap_fragmenter.h"

#include <algorithm>
#include <fstream>
#include <iterator>
#include <stdexcept>

namespace dcada::wire::testing {
namespace {

std::uint32_t Le32(const std::vector<std::uint8_t>& b, std::size_t at) {
  return std::uint32_t{b[at]} | std::uint32_t{b[at + 1]} << 8 | std::uint32_t{b[at + 2]} << 16 |
         std::uint32_t{b[at + 3]} << 24;
}

void PutLe32(std::vector<std::uint8_t>* b, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b->push_back(static_cast<std::uint8_t>((v >> (8 * i)) & 0xffU));
}

void PutBe16(std::uint8_t* p, std::size_t v) {
  p[0] = static_cast<std::uint8_t>((v >> 8) & 0xffU);
  p[1] = static_cast<std::uint8_t>(v & 0xffU);
}

void SetIpChecksum(std::uint8_t* ip, std::size_t ihl) {
  ip[10] = ip[11] = 0;
  std::uint32_t sum = 0;
  for (std::size_t i = 0; i < ihl; i += 2) sum += std::uint32_t{ip[i]} << 8 | ip[i + 1];
  while (sum >> 16) sum = (sum & 0xffffU) + (sum >> 16);
  PutBe16(ip + 10, ~sum & 0xffffU);
}

}  // namespace

PcapFile ReadPcap(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  const std::vector<std::uint8_t> b((std::istreambuf_iterator<char>(in)),
                                    std::istreambuf_iterator<char>());
  if (b.size() < 24 || Le32(b, 0) != 0xa1b2c3d4U) {
    throw std::runtime_error(path.string() + ": not a little-endian microsecond pcap file");
  }
  PcapFile f;
  f.header.assign(b.begin(), b.begin() + 24);
  std::size_t at = 24;
  while (at + 16 <= b.size()) {
    PcapRecord r;
    r.ts_sec = Le32(b, at);
    r.ts_usec = Le32(b, at + 4);
    const std::uint32_t caplen = Le32(b, at + 8);
    at += 16;
    if (caplen > b.size() - at) throw std::runtime_error(path.string() + ": truncated record");
    r.data.assign(b.begin() + static_cast<std::ptrdiff_t>(at),
                  b.begin() + static_cast<std::ptrdiff_t>(at + caplen));
    at += caplen;
    f.records.push_back(std::move(r));
  }
  return f;
}

void WritePcap(const std::filesystem::path& path, const PcapFile& file) {
  std::vector<std::uint8_t> b = file.header;
  for (const PcapRecord& r : file.records) {
    PutLe32(&b, r.ts_sec);
    PutLe32(&b, r.ts_usec);
    PutLe32(&b, static_cast<std::uint32_t>(r.data.size()));
    PutLe32(&b, static_cast<std::uint32_t>(r.data.size()));
    b.insert(b.end(), r.data.begin(), r.data.end());
  }
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
  if (!out) throw std::runtime_error(path.string() + ": cannot write");
}

std::vector<std::vector<std::uint8_t>> FragmentFrame(const std::vector<std::uint8_t>& frame,
                                                     std::size_t link_bytes, std::size_t mtu,
                                                     bool reverse) {
  const std::uint8_t* ip = frame.data() + link_bytes;
  const std::size_t ihl = std::size_t{ip[0] & 0x0fU} * 4;
  const std::size_t total = std::size_t{ip[2]} << 8 | ip[3];
  if (total <= mtu) return {frame};
  const std::size_t chunk = (mtu - ihl) / 8 * 8;
  const std::size_t payload = total - ihl;
  std::vector<std::vector<std::uint8_t>> out;
  for (std::size_t offset = 0; offset < payload; offset += chunk) {
    const std::size_t n = std::min(chunk, payload - offset);
    std::vector<std::uint8_t> f(frame.begin(),
                                frame.begin() + static_cast<std::ptrdiff_t>(link_bytes + ihl));
    const auto from = frame.begin() + static_cast<std::ptrdiff_t>(link_bytes + ihl + offset);
    f.insert(f.end(), from, from + static_cast<std::ptrdiff_t>(n));
    std::uint8_t* h = f.data() + link_bytes;
    PutBe16(h + 2, ihl + n);
    const bool more = offset + n < payload;
    PutBe16(h + 6, (more ? 0x2000U : 0U) | (offset / 8));
    SetIpChecksum(h, ihl);
    out.push_back(std::move(f));
  }
  if (reverse) std::reverse(out.begin(), out.end());
  return out;
}

FragmentCounts FragmentPcap(const std::filesystem::path& in, const std::filesystem::path& out,
                            std::size_t mtu, bool reverse) {
  const PcapFile original = ReadPcap(in);
  PcapFile fragmented;
  fragmented.header = original.header;
  FragmentCounts counts;
  constexpr std::size_t kEthernet = 14;
  for (const PcapRecord& r : original.records) {
    const auto frames = FragmentFrame(r.data, kEthernet, mtu, reverse);
    if (frames.size() > 1) {
      ++counts.datagrams_fragmented;
      counts.fragments += frames.size();
    }
    for (const auto& f : frames) fragmented.records.push_back({r.ts_sec, r.ts_usec, f});
  }
  WritePcap(out, fragmented);
  return counts;
}

}  // namespace dcada::wire::testing
