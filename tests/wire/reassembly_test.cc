// IPv4 reassembly on synthetic fragments: in order, out of order, duplicated, incomplete,
// timed out, and through the frame decoder.
#include "common/wire/ipv4_reassembly.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <numeric>
#include <vector>

#include "common/wire/packet.h"
#include "tests/wire/pcap_fragmenter.h"

namespace dcada::wire {
namespace {

using Buf = std::vector<std::uint8_t>;

// a loopback Ethernet frame with an IPv4/UDP datagram of `payload_size` bytes (0, 1, 2, ...)
Buf UdpFrame(std::size_t payload_size, std::uint16_t id) {
  Buf f(14 + 20 + 8 + payload_size, 0);
  auto put16 = [&](std::size_t at, std::size_t v) {
    f[at] = static_cast<std::uint8_t>((v >> 8) & 0xff);
    f[at + 1] = static_cast<std::uint8_t>(v & 0xff);
  };
  put16(12, 0x0800);  // IPv4
  std::uint8_t* ip = f.data() + 14;
  ip[0] = 0x45;
  put16(14 + 2, 20 + 8 + payload_size);
  put16(14 + 4, id);
  ip[8] = 64;
  ip[9] = 17;
  ip[12] = 127;
  ip[15] = 1;
  ip[16] = 127;
  ip[19] = 2;
  put16(34, 7500);
  put16(36, 7501);
  put16(38, 8 + payload_size);
  for (std::size_t i = 0; i < payload_size; ++i) f[42 + i] = static_cast<std::uint8_t>(i % 251);
  return f;
}

Ipv4View View(const Buf& frame) {
  const auto ip = DecodeIpv4(kLinkEthernet, frame);
  EXPECT_TRUE(ip);
  return *ip;
}

// feeds fragments in the given order; returns the UDP payload when it completed
std::optional<Buf> Feed(Ipv4Reassembler* r, const std::vector<Buf>& fragments,
                        const std::vector<std::size_t>& order) {
  std::optional<Buf> whole;
  for (const std::size_t i : order) {
    auto got = r->Add(0.0, View(fragments[i]));
    if (got) {
      EXPECT_FALSE(whole) << "completed twice";
      const UdpView udp = DecodeUdpPayload(*got);
      whole = Buf(udp.payload.begin(), udp.payload.end());
    }
  }
  return whole;
}

Buf Payload(const Buf& frame) {
  const auto udp = DecodeUdp(kLinkEthernet, frame);
  EXPECT_TRUE(udp);
  return Buf(udp->payload.begin(), udp->payload.end());
}

TEST(Reassembly, FragmentsAreIpv4FragmentsTheDecoderDoesNotPassAsUdp) {
  const Buf frame = UdpFrame(4000, 7);
  const auto fragments = testing::FragmentFrame(frame, 14, 1500);
  ASSERT_EQ(fragments.size(), 3U);  // 1480 + 1480 + 1048 bytes of IP payload
  for (std::size_t i = 0; i < fragments.size(); ++i) {
    const Ipv4View v = View(fragments[i]);
    EXPECT_TRUE(v.IsFragment());
    EXPECT_EQ(v.fragment_offset, 1480 * i);
    EXPECT_EQ(v.more_fragments, i + 1 < fragments.size());
    EXPECT_FALSE(DecodeUdp(kLinkEthernet, fragments[i]));
  }
  EXPECT_FALSE(View(frame).IsFragment());
}

TEST(Reassembly, InOrderOutOfOrderAndDuplicated) {
  const Buf frame = UdpFrame(5000, 9);
  const Buf expected = Payload(frame);
  const auto fragments = testing::FragmentFrame(frame, 14, 1500);
  ASSERT_EQ(fragments.size(), 4U);
  for (const std::vector<std::size_t>& order :
       {std::vector<std::size_t>{0, 1, 2, 3}, {3, 2, 1, 0}, {2, 0, 3, 1}, {0, 0, 1, 3, 2}}) {
    Ipv4Reassembler r;
    const auto whole = Feed(&r, fragments, order);
    ASSERT_TRUE(whole);
    EXPECT_EQ(*whole, expected);
    EXPECT_EQ(r.stats().reassembled_datagrams, 1U);
    EXPECT_EQ(r.stats().reassembled_fragments, 4U);
    EXPECT_EQ(r.stats().duplicate_fragments, order.size() - 4);
    r.Finish();
    EXPECT_EQ(r.stats().incomplete_datagrams, 0U);
  }
}

TEST(Reassembly, MissingFragmentsAreCountedAtTheEnd) {
  const auto fragments = testing::FragmentFrame(UdpFrame(5000, 11), 14, 1500);
  for (const std::size_t missing : {std::size_t{1}, std::size_t{2}, std::size_t{3}}) {
    Ipv4Reassembler r;
    std::vector<std::size_t> order;
    for (std::size_t i = 0; i < fragments.size(); ++i) {
      if (i != missing) order.push_back(i);
    }
    EXPECT_FALSE(Feed(&r, fragments, order)) << "missing " << missing;
    r.Finish();
    EXPECT_EQ(r.stats().incomplete_datagrams, 1U);
    EXPECT_EQ(r.stats().incomplete_fragments, 3U);
    std::uint64_t bytes = 0;
    for (const std::size_t i : order) bytes += View(fragments[i]).payload.size();
    EXPECT_EQ(r.stats().incomplete_bytes, bytes);
    EXPECT_EQ(r.stats().reassembled_datagrams, 0U);
    EXPECT_EQ(r.stats().foreign_fragments, 0U);
  }
}

TEST(Reassembly, LaterFragmentsWithoutTheirFirstAreForeign) {
  // what a port filter lets through of another port's datagram: its later fragments only
  const auto fragments = testing::FragmentFrame(UdpFrame(5000, 12), 14, 1500);
  Ipv4Reassembler r;
  EXPECT_FALSE(Feed(&r, fragments, {1, 2, 3}));
  r.Finish();
  EXPECT_EQ(r.stats().incomplete_datagrams, 0U);
  EXPECT_EQ(r.stats().foreign_fragments, 3U);
  EXPECT_EQ(r.stats().foreign_bytes, 1480U + 1480U + (5008U - 3 * 1480U));
}

TEST(Reassembly, DatagramsAreKeptApartByIdAndTimedOut) {
  const auto a = testing::FragmentFrame(UdpFrame(3000, 1), 14, 1500);
  const auto b = testing::FragmentFrame(UdpFrame(3100, 2), 14, 1500);
  Ipv4Reassembler r(/*timeout_s=*/30);
  // interleaved: a0 b0 a1 b1 a2 b2
  for (std::size_t i = 0; i < a.size(); ++i) {
    const auto got_a = r.Add(1.0, View(a[i]));
    const auto got_b = r.Add(1.0, View(b[i]));
    EXPECT_EQ(got_a.has_value(), i + 1 == a.size());
    EXPECT_EQ(got_b.has_value(), i + 1 == b.size());
    if (got_b) {
      const UdpView udp = DecodeUdpPayload(*got_b);
      EXPECT_EQ(Buf(udp.payload.begin(), udp.payload.end()), Payload(UdpFrame(3100, 2)));
    }
  }
  EXPECT_EQ(r.stats().reassembled_datagrams, 2U);
  // the first fragment of a datagram whose rest comes too late is given up
  EXPECT_FALSE(r.Add(2.0, View(a[0])));
  EXPECT_FALSE(r.Add(40.0, View(a[1])));
  EXPECT_EQ(r.stats().incomplete_datagrams, 1U);
  EXPECT_EQ(r.stats().incomplete_fragments, 1U);
}

}  // namespace
}  // namespace dcada::wire
