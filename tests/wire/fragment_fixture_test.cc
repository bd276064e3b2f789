// The committed fixture re-fragmented as a 1500-byte (and a 576-byte, fragments last first)
// MTU would have sent it: the analysis of the fragmented capture equals that of the original
// cell for cell and topic for topic; only the frame and fragment counters differ. A capture
// that lost one fragment is reported invalid.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "common/wire/analysis.h"
#include "common/wire/report.h"
#include "common/wire/validity.h"
#include "tests/wire/pcap_fragmenter.h"

namespace dcada::wire {
namespace {

namespace fs = std::filesystem;

const fs::path kFixtures = fs::path(DCADA_SOURCE_DIR) / "tests/wire/fixtures";

fs::path TempDir() {
  fs::path dir = fs::path(::testing::TempDir()) / "dcada_wire_fragment_test";
  fs::create_directories(dir);
  return dir;
}

// wire.json without the capture block (file names, frame and fragment counters) and the
// warnings (which name the file)
nlohmann::ordered_json WithoutCapture(nlohmann::ordered_json j) {
  j.erase("capture");
  j.erase("warnings");
  return j;
}

TEST(FragmentedFixture, AnalysisEqualsTheOriginalAtMtu1500And576) {
  const RunCounts counts = ReadRunCounts(kFixtures / "small_run");
  const WireResult original = AnalyzeCaptureFile(kFixtures / "small_run.pcap");
  ASSERT_EQ(original.fragments.fragments, 0U);
  const auto expected = WireJson(original, counts);
  struct Case {
    std::size_t mtu;
    bool reverse;
  };
  for (const Case c : {Case{1500, false}, Case{576, true}}) {
    SCOPED_TRACE("mtu " + std::to_string(c.mtu));
    const fs::path file = TempDir() / ("mtu" + std::to_string(c.mtu) + ".pcap");
    const auto made = testing::FragmentPcap(kFixtures / "small_run.pcap", file, c.mtu, c.reverse);
    ASSERT_GT(made.datagrams_fragmented, 0U);
    const WireResult r = AnalyzeCaptureFile(file);
    EXPECT_EQ(r.fragments.fragments, made.fragments);
    EXPECT_EQ(r.fragments.reassembled_datagrams, made.datagrams_fragmented);
    EXPECT_EQ(r.fragments.reassembled_fragments, made.fragments);
    EXPECT_EQ(r.fragments.incomplete_datagrams, 0U);
    EXPECT_EQ(r.frames, original.frames - made.datagrams_fragmented + made.fragments);
    EXPECT_EQ(r.datagrams, original.datagrams);
    EXPECT_EQ(r.udp_bytes, original.udp_bytes);
    EXPECT_EQ(r.endpoints_mapped, original.endpoints_mapped);
    EXPECT_EQ(r.ChannelTotal(Channel::kUnmapped).rtps_bytes, 0U);
    const auto j = WireJson(r, counts);
    EXPECT_TRUE(j["valid"].get<bool>()) << j["invalid_reasons"].dump();
    // every cell, topic, endpoint and series bin (a diff here is long: compare the dumps)
    EXPECT_TRUE(WithoutCapture(j) == WithoutCapture(expected));
    EXPECT_EQ(j["warnings"].size(), expected["warnings"].size());
    fs::remove(file);
  }
}

TEST(FragmentedFixture, ALostFragmentMakesTheCaptureInvalid) {
  const fs::path whole = TempDir() / "whole.pcap";
  testing::FragmentPcap(kFixtures / "small_run.pcap", whole, 576);
  testing::PcapFile f = testing::ReadPcap(whole);
  // drop the second fragment (MF set, offset 552) of the first fragmented datagram
  for (std::size_t i = 0; i < f.records.size(); ++i) {
    const auto& d = f.records[i].data;
    if ((d[14 + 6] & 0x20) != 0 && ((d[14 + 6] & 0x1f) << 8 | d[14 + 7]) == 552 / 8) {
      f.records.erase(f.records.begin() + static_cast<std::ptrdiff_t>(i));
      break;
    }
  }
  const fs::path lossy = TempDir() / "lost_fragment.pcap";
  testing::WritePcap(lossy, f);
  const WireResult r = AnalyzeCaptureFile(lossy);
  EXPECT_EQ(r.fragments.incomplete_datagrams, 1U);
  EXPECT_GT(r.fragments.incomplete_bytes, 0U);
  const Validity v = Validate(r, ReadRunCounts(kFixtures / "small_run"), {});
  EXPECT_FALSE(v.valid);
  ASSERT_FALSE(v.reasons.empty());
  EXPECT_NE(v.reasons.front().find("never completed"), std::string::npos) << v.reasons.front();
  fs::remove(whole);
  fs::remove(lossy);
}

}  // namespace
}  // namespace dcada::wire
