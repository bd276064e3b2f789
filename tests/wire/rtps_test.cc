// The RTPS, IPv4/UDP and SEDP decoders and the attribution on hand-built messages.
#include "common/wire/rtps.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "common/protocol/topics.h"
#include "common/wire/analysis.h"
#include "common/wire/endpoint_qos.h"
#include "common/wire/live_capture.h"
#include "common/wire/packet.h"

namespace dcada::wire {
namespace {

using Buf = std::vector<std::uint8_t>;

void Put16(Buf* b, std::uint16_t v, bool little) {
  if (little) {
    b->push_back(static_cast<std::uint8_t>(v & 0xff));
    b->push_back(static_cast<std::uint8_t>(v >> 8));
  } else {
    b->push_back(static_cast<std::uint8_t>(v >> 8));
    b->push_back(static_cast<std::uint8_t>(v & 0xff));
  }
}
void Put32(Buf* b, std::uint32_t v, bool little) {
  for (int i = 0; i < 4; ++i) {
    const int shift = little ? 8 * i : 8 * (3 - i);
    b->push_back(static_cast<std::uint8_t>((v >> shift) & 0xff));
  }
}

GuidPrefix Prefix(std::uint8_t tag) {
  GuidPrefix p{};
  p.fill(tag);
  return p;
}

Buf Header(const GuidPrefix& prefix) {
  Buf b = {'R', 'T', 'P', 'S', 2, 1, 0x01, 0x10};
  b.insert(b.end(), prefix.begin(), prefix.end());
  return b;
}

// a DATA submessage with `payload` (and the D flag), no inline QoS
void AddData(Buf* b, std::uint32_t writer, std::int64_t sn, const Buf& payload, bool little,
             bool zero_length = false) {
  b->push_back(kData);
  b->push_back(static_cast<std::uint8_t>(0x04 | (little ? 1 : 0)));
  Put16(b, zero_length ? 0 : static_cast<std::uint16_t>(20 + payload.size()), little);
  Put16(b, 0, little);   // extraFlags
  Put16(b, 16, little);  // octetsToInlineQos
  Put32(b, 0, false);    // readerId
  Put32(b, writer, false);
  Put32(b, static_cast<std::uint32_t>(sn >> 32), little);
  Put32(b, static_cast<std::uint32_t>(sn & 0xffffffff), little);
  b->insert(b->end(), payload.begin(), payload.end());
}

void AddHeartbeat(Buf* b, std::uint32_t writer, bool little) {
  b->push_back(kHeartbeat);
  b->push_back(little ? 1 : 0);
  Put16(b, 28, little);
  Put32(b, 0, false);
  Put32(b, writer, false);
  for (int i = 0; i < 5; ++i) Put32(b, 1, little);
}

// a SEDP publication payload: PL_CDR with PID_ENDPOINT_GUID and PID_TOPIC_NAME
Buf SedpPayload(const Guid& guid, const std::string& topic, bool little) {
  Buf b = {0x00, static_cast<std::uint8_t>(little ? 0x03 : 0x02), 0, 0};
  Put16(&b, 0x005a, little);
  Put16(&b, 16, little);
  b.insert(b.end(), guid.prefix.begin(), guid.prefix.end());
  Put32(&b, guid.entity, false);
  const auto n = static_cast<std::uint32_t>(topic.size() + 1);
  const std::uint32_t padded = (n + 3) / 4 * 4;
  Put16(&b, 0x0005, little);
  Put16(&b, static_cast<std::uint16_t>(4 + padded), little);
  Put32(&b, n, little);
  b.insert(b.end(), topic.begin(), topic.end());
  for (std::uint32_t i = static_cast<std::uint32_t>(topic.size()); i < padded; ++i) b.push_back(0);
  Put16(&b, 0x0001, little);
  Put16(&b, 0, little);
  return b;
}

TEST(Rtps, DecodesHeaderAndDataInBothEndiannesses) {
  for (const bool little : {true, false}) {
    Buf m = Header(Prefix(7));
    AddData(&m, 0x00001203, (std::int64_t{1} << 32) + 5, {1, 2, 3, 4, 5, 6, 7, 8}, little);
    AddHeartbeat(&m, 0x00001203, little);
    const RtpsMessage r = ParseRtpsMessage(m);
    EXPECT_EQ(r.version_major, 2);
    EXPECT_EQ(r.vendor, 0x0110);
    EXPECT_EQ(r.prefix, Prefix(7));
    ASSERT_EQ(r.submessages.size(), 2U);
    const Submessage& d = r.submessages[0];
    EXPECT_EQ(d.id, kData);
    EXPECT_EQ(d.LittleEndian(), little);
    EXPECT_EQ(d.size, 32U);
    EXPECT_EQ(d.writer_id, 0x00001203U);
    EXPECT_EQ(d.sequence, (std::int64_t{1} << 32) + 5);
    EXPECT_EQ(d.payload_offset, 20U + 24U);
    EXPECT_EQ(d.payload_size, 8U);
    EXPECT_EQ(r.submessages[1].id, kHeartbeat);
    EXPECT_EQ(r.submessages[1].offset, 52U);
    EXPECT_EQ(r.submessages[1].size, 32U);
  }
}

TEST(Rtps, ZeroOctetsToNextHeaderRunsToTheEnd) {
  Buf m = Header(Prefix(1));
  AddHeartbeat(&m, 0x00001203, true);
  AddData(&m, 0x00001203, 1, {9, 9, 9, 9}, true, /*zero_length=*/true);
  const RtpsMessage r = ParseRtpsMessage(m);
  ASSERT_EQ(r.submessages.size(), 2U);
  EXPECT_EQ(r.submessages[1].size, 28U);
  EXPECT_EQ(r.submessages[1].payload_size, 4U);
}

TEST(Rtps, TruncatedInputIsAnError) {
  Buf m = Header(Prefix(1));
  AddData(&m, 0x00001203, 1, {1, 2, 3, 4}, true);
  for (std::size_t n = 0; n < m.size(); ++n) {
    const Buf cut(m.begin(), m.begin() + static_cast<std::ptrdiff_t>(n));
    if (n == kRtpsHeaderSize) {
      EXPECT_TRUE(ParseRtpsMessage(cut).submessages.empty());  // a header alone is a message
    } else {
      EXPECT_THROW(ParseRtpsMessage(cut), WireError) << n;
    }
  }
  EXPECT_NO_THROW(ParseRtpsMessage(m));
  Buf short_data = Header(Prefix(1));
  short_data.insert(short_data.end(), {kData, 0x05, 8, 0, 0, 0, 16, 0, 0, 0, 0, 0});
  EXPECT_THROW(ParseRtpsMessage(short_data), WireError);
}

TEST(Rtps, NotRtps) {
  EXPECT_FALSE(IsRtps(Buf{0}));
  EXPECT_THROW(ParseRtpsMessage(Buf{0}), WireError);
}

TEST(Sedp, ParsesTopicAndGuidBothEndiannesses) {
  const Guid g{Prefix(3), 0x00000102};
  for (const bool little : {true, false}) {
    const auto info = ParseSedpEndpoint(SedpPayload(g, "dcada_team_return", little));
    ASSERT_TRUE(info);
    EXPECT_EQ(info->topic, "dcada_team_return");
    EXPECT_EQ(info->guid, g);
  }
  Buf p = SedpPayload(g, "dcada_team_return", true);
  p.resize(p.size() - 12);
  EXPECT_THROW(ParseSedpEndpoint(p), WireError);
  EXPECT_THROW(ParseSedpEndpoint(Buf{0, 1, 0, 0}), WireError);
}

TEST(Sedp, ParsesTypeAndQos) {
  const Guid g{Prefix(3), 0x00000102};
  for (const bool little : {true, false}) {
    Buf p = SedpPayload(g, "dcada_team_return", little);
    p.resize(p.size() - 4);  // before the sentinel
    const std::string type = "dcada::Return";
    Put16(&p, 0x0007, little);
    Put16(&p, 4 + 16, little);
    Put32(&p, static_cast<std::uint32_t>(type.size() + 1), little);
    p.insert(p.end(), type.begin(), type.end());
    p.resize(p.size() + 16 - type.size(), 0);
    Put16(&p, 0x001a, little);  // reliability: reliable, 1.5 s
    Put16(&p, 12, little);
    Put32(&p, 2, little);
    Put32(&p, 1, little);
    Put32(&p, 0x80000000U, little);
    Put16(&p, 0x0040, little);  // history: keep last 7
    Put16(&p, 8, little);
    Put32(&p, 0, little);
    Put32(&p, 7, little);
    Put16(&p, 0x0023, little);  // deadline: infinite
    Put16(&p, 8, little);
    Put32(&p, 0x7fffffff, little);
    Put32(&p, 0xffffffffU, little);
    Put16(&p, 0x0001, little);
    Put16(&p, 0, little);
    const auto info = ParseSedpEndpoint(p);
    ASSERT_TRUE(info);
    EXPECT_EQ(info->type, type);
    EXPECT_EQ(info->qos.reliability, 2U);
    ASSERT_TRUE(info->qos.max_blocking);
    EXPECT_DOUBLE_EQ(info->qos.max_blocking->Millis(), 1500.0);
    EXPECT_EQ(info->qos.history, 0U);
    EXPECT_EQ(info->qos.history_depth, 7);
    ASSERT_TRUE(info->qos.deadline);
    EXPECT_TRUE(info->qos.deadline->Infinite());
    EXPECT_FALSE(info->qos.durability);  // omitted: the default, said by from_default
    const auto j = EndpointJson(Endpoint{*info, /*writer=*/true});
    EXPECT_EQ(j["reliability"], "reliable");
    EXPECT_EQ(j["history"], "keep_last 7");
    EXPECT_EQ(j["durability"], "volatile");
    EXPECT_EQ(j["deadline_ms"], "infinite");
    EXPECT_EQ(j["from_default"],
              nlohmann::ordered_json({"durability", "liveliness", "latency_budget", "ownership"}));
  }
}

TEST(Packet, DomainFilterMatchesDestinationPortsOnly) {
  EXPECT_EQ(DomainFilter(0), "udp dst portrange 7400-7649 or (udp and ip[6:2] & 0x1fff != 0)");
  EXPECT_EQ(DomainFilter(3), "udp dst portrange 8150-8399 or (udp and ip[6:2] & 0x1fff != 0)");
}

TEST(Packet, DecodesLoopbackEthernetFrame) {
  Buf f(12, 0);
  f.insert(f.end(), {0x08, 0x00});
  const Buf payload = {'R', 'T', 'P', 'S'};
  f.insert(f.end(), {0x45, 0,  0,    static_cast<std::uint8_t>(20 + 8 + payload.size()),
                     0,    0,  0x40, 0,
                     64,   17, 0,    0,
                     127,  0,  0,    1,
                     127,  0,  0,    1});
  f.insert(f.end(),
           {0x1d, 0x4c, 0x1d, 0x4d, 0, static_cast<std::uint8_t>(8 + payload.size()), 0, 0});
  f.insert(f.end(), payload.begin(), payload.end());
  const auto udp = DecodeUdp(kLinkEthernet, f);
  ASSERT_TRUE(udp);
  EXPECT_EQ(udp->src_port, 7500);
  EXPECT_EQ(udp->dst_port, 7501);
  EXPECT_EQ(Buf(udp->payload.begin(), udp->payload.end()), payload);
  // the same IPv4 packet behind DLT_NULL
  Buf n = {2, 0, 0, 0};
  n.insert(n.end(), f.begin() + 14, f.end());
  EXPECT_TRUE(DecodeUdp(kLinkNull, n));
  f.resize(f.size() - 1);
  EXPECT_THROW(DecodeUdp(kLinkEthernet, f), WireError);
  f[12] = 0x86;  // IPv6: not ours
  EXPECT_FALSE(DecodeUdp(kLinkEthernet, f));
}

TEST(Analysis, MapsWritersToChannelsFromSedp) {
  const GuidPrefix coordinator = Prefix(5);
  const Guid writer{coordinator, 0x00000102};
  Buf sedp = Header(coordinator);
  AddData(&sedp, kSedpPublicationsWriter, 1, SedpPayload(writer, "dcada_team_return", true), true);
  Buf data = Header(coordinator);
  AddData(&data, writer.entity, 1, Buf(16, 0xab), true);
  AddHeartbeat(&data, writer.entity, true);
  // data before the announcement: attribution does not depend on the order
  const std::vector<Datagram> datagrams = {
      {0.0, 1, 2, data}, {0.1, 1, 2, sedp}, {0.2, 1, 2, data}, {0.3, 1, 2, Buf{0}}};
  const WireResult r = Analyze(datagrams);
  EXPECT_EQ(r.endpoints_mapped, 1U);
  const Cell& payload = r.at(Channel::kTeam, Kind::kPayload);
  EXPECT_EQ(payload.packets, 2U);
  EXPECT_EQ(payload.udp_bytes, 2 * data.size());
  EXPECT_EQ(payload.rtps_bytes, 32U);
  EXPECT_EQ(r.at(Channel::kTeam, Kind::kDataHeader).rtps_bytes, 2 * 24U);
  EXPECT_EQ(r.at(Channel::kTeam, Kind::kHeartbeat).rtps_bytes, 2 * 32U);
  EXPECT_EQ(r.at(Channel::kTeam, Kind::kMessageHeader).rtps_bytes, 2 * 20U);
  EXPECT_EQ(r.ChannelTotal(Channel::kTeam).data, 2U);
  EXPECT_EQ(r.ChannelTotal(Channel::kTeam).rtps_bytes, 2 * data.size());
  EXPECT_EQ(r.ChannelTotal(Channel::kDiscovery).rtps_bytes, sedp.size());
  EXPECT_EQ(r.at(Channel::kNonRtps, Kind::kOther).udp_bytes, 1U);
  const TopicStats& t = r.topics.at("dcada_team_return");
  EXPECT_EQ(t.data_submessages, 2U);
  EXPECT_EQ(t.samples, 1U);  // the same sequence number twice
  EXPECT_EQ(t.writers, 1U);
  std::uint64_t udp = 0;
  for (const auto& row : r.cells) {
    for (const Cell& c : row) udp += c.udp_bytes;
  }
  EXPECT_EQ(udp, r.udp_bytes);
}

TEST(Analysis, TopicChannels) {
  EXPECT_EQ(ChannelOfTopic("dcada_world_observation_r3"), Channel::kObservation);
  EXPECT_EQ(ChannelOfTopic("dcada_world_action"), Channel::kAction);  // older captures
  EXPECT_EQ(ChannelOfTopic(protocol::ActionTopic(3)), Channel::kAction);
  EXPECT_EQ(ChannelOfTopic(protocol::StatusTopic("robot3")), Channel::kLogger);
  EXPECT_EQ(ChannelOfTopic("dcada_world_rollout_start"), Channel::kRolloutStart);
  EXPECT_EQ(ChannelOfTopic("dcada_world_x"), Channel::kWorldOther);
  EXPECT_EQ(ChannelOfTopic("dcada_team_decision"), Channel::kTeam);
  EXPECT_EQ(ChannelOfTopic("dcada_log_status"), Channel::kLogger);
  EXPECT_EQ(ChannelOfTopic("other"), Channel::kUnmapped);
}

}  // namespace
}  // namespace dcada::wire
