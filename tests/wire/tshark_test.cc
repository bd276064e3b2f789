// `dcada wire`'s decoding against an independent one: Wireshark's RTPS dissector (tshark, with
// IPv4 reassembly on) on the committed fixture and on copies of it fragmented at a 1500- and a
// 576-byte MTU. Compared: RTPS datagrams, their UDP bytes, RTPS bytes (header and every
// submessage's 4 + octetsToNextHeader), DATA/DATA_FRAG submessages per topic, the SEDP topics
// and endpoint GUIDs. Skipped, naming the package, where tshark is not installed
// (deploy/setup.sh installs it).
#include <gtest/gtest.h>

#include <array>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "common/wire/analysis.h"
#include "common/wire/endpoint_qos.h"
#include "tests/wire/pcap_fragmenter.h"

namespace dcada::wire {
namespace {

namespace fs = std::filesystem;

const fs::path kFixture = fs::path(DCADA_SOURCE_DIR) / "tests/wire/fixtures/small_run.pcap";

std::vector<std::string> Split(const std::string& s, char sep) {
  std::vector<std::string> out;
  if (s.empty()) return out;
  std::string item;
  std::istringstream in(s);
  while (std::getline(in, item, sep)) out.push_back(item);
  if (s.back() == sep) out.emplace_back();
  return out;
}

std::string HexDigits(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (std::isxdigit(static_cast<unsigned char>(c)) != 0) {
      out.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
    }
  }
  return out;
}

// what tshark decodes of one capture
struct TsharkView {
  std::uint64_t rtps_datagrams = 0;
  std::uint64_t udp_payload_bytes = 0;
  std::uint64_t rtps_bytes = 0;
  std::uint64_t data_submessages = 0;
  std::map<std::string, std::string> endpoint_topic;  // endpoint GUID hex -> topic
  std::map<std::string, std::uint64_t> topic_data;    // DATA/DATA_FRAG per topic
};

TsharkView RunTshark(const fs::path& pcap) {
  const std::string command =
      "tshark -r '" + pcap.string() +
      "' -o ip.defragment:TRUE -Y rtps -T fields -E separator=/t -E occurrence=a "
      "-E aggregator=';' -e udp.length -e rtps.guidPrefix.src -e rtps.sm.id "
      "-e rtps.sm.octetsToNextHeader -e rtps.sm.wrEntityId -e rtps.param.endpoint_guid "
      "-e rtps.param.topicName 2>/dev/null";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), &pclose);
  EXPECT_TRUE(pipe) << command;
  std::string text;
  std::array<char, 4096> buf{};
  while (pipe && fgets(buf.data(), buf.size(), pipe.get()) != nullptr) text.append(buf.data());
  TsharkView v;
  struct Sub {
    std::string writer;  // source prefix + writer entity
    bool data;
  };
  std::vector<Sub> subs;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    const auto f = Split(line, '\t');
    if (f.size() < 5) continue;
    ++v.rtps_datagrams;
    const std::uint64_t udp = std::stoull(f[0]) - 8;
    v.udp_payload_bytes += udp;
    const std::string prefix = HexDigits(f[1]);
    const auto ids = Split(f[2], ';');
    const auto octets = Split(f[3], ';');
    const auto writers = Split(f[4], ';');
    EXPECT_EQ(ids.size(), octets.size()) << line;
    std::uint64_t offset = 20;
    std::size_t w = 0;
    for (std::size_t i = 0; i < ids.size() && i < octets.size(); ++i) {
      const unsigned long id = std::stoul(ids[i], nullptr, 16);
      const std::uint64_t n = std::stoull(octets[i]);
      const bool pad_or_ts = id == 0x01 || id == 0x09;
      offset += (n == 0 && !pad_or_ts) ? udp - offset : 4 + n;
      // the submessages that carry a writerId, in tshark's order
      const bool has_writer = id == 0x06 || id == 0x07 || id == 0x08 || id == 0x12 || id == 0x13 ||
                              id == 0x15 || id == 0x16;
      if (!has_writer) continue;
      EXPECT_LT(w, writers.size()) << line;
      if (w >= writers.size()) break;
      const std::string writer = prefix + HexDigits(writers[w++].substr(2));  // after "0x"
      if (id == 0x15 || id == 0x16) {
        ++v.data_submessages;
        subs.push_back({writer, true});
      }
    }
    v.rtps_bytes += offset;
    if (f.size() >= 7) {
      const auto guids = Split(f[5], ';');
      const auto topics = Split(f[6], ';');
      if (guids.size() == topics.size()) {
        for (std::size_t i = 0; i < guids.size(); ++i) {
          v.endpoint_topic.emplace(HexDigits(guids[i]), topics[i]);
        }
      }
    }
  }
  for (const Sub& s : subs) {
    const auto it = v.endpoint_topic.find(s.writer);
    if (it != v.endpoint_topic.end()) ++v.topic_data[it->second];
  }
  return v;
}

std::string GuidHex(const Guid& g) { return HexDigits(GuidText(g)); }

TEST(Tshark, DcadaWireAgreesWithWiresharksDissector) {
  if (std::system("command -v tshark > /dev/null 2>&1") != 0) {
    GTEST_SKIP() << "tshark is not installed (Debian package 'tshark'; deploy/setup.sh "
                    "installs it): the cross-check against Wireshark's RTPS dissector is skipped";
  }
  const fs::path dir = fs::path(::testing::TempDir()) / "dcada_wire_tshark_test";
  fs::create_directories(dir);
  std::vector<fs::path> files = {kFixture, dir / "mtu1500.pcap", dir / "mtu576.pcap"};
  ASSERT_GT(testing::FragmentPcap(kFixture, files[1], 1500).datagrams_fragmented, 0U);
  ASSERT_GT(testing::FragmentPcap(kFixture, files[2], 576, true).datagrams_fragmented, 0U);
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.string());
    const WireResult r = AnalyzeCaptureFile(file);
    const TsharkView t = RunTshark(file);
    ASSERT_GT(t.rtps_datagrams, 0U) << "tshark decoded nothing";
    EXPECT_EQ(t.rtps_datagrams, r.rtps_datagrams);
    const std::uint64_t non_rtps = r.at(Channel::kNonRtps, Kind::kOther).udp_bytes;
    EXPECT_EQ(t.udp_payload_bytes, r.udp_bytes - non_rtps);
    std::uint64_t rtps = 0, data = 0;
    for (std::size_t c = 0; c < kChannelCount; ++c) {
      rtps += r.ChannelTotal(static_cast<Channel>(c)).rtps_bytes;
      data += r.ChannelTotal(static_cast<Channel>(c)).data;
    }
    EXPECT_EQ(t.rtps_bytes, rtps);
    EXPECT_EQ(t.data_submessages, data);
    // every endpoint dcada wire learnt, with the same topic, and no other
    std::map<std::string, std::string> ours;
    for (const Endpoint& e : r.endpoints) ours.emplace(GuidHex(e.info.guid), e.info.topic);
    EXPECT_EQ(ours.size(), r.endpoints_mapped);
    EXPECT_EQ(t.endpoint_topic, ours);
    std::map<std::string, std::uint64_t> our_data;
    for (const auto& [name, s] : r.topics) {
      if (s.data_submessages > 0) our_data[name] = s.data_submessages;
    }
    EXPECT_EQ(t.topic_data, our_data);
    EXPECT_GE(our_data.size(), 10U);  // observations x4, action, rollout start, team x4, ...
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace dcada::wire
