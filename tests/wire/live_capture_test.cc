// A live capture on lo (root or CAP_NET_RAW; skipped without): the domain filter takes the
// domain's destination ports only, and Stop() writes the capture's statistics beside the file.
#include "common/wire/live_capture.h"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "common/wire/capture_file.h"

namespace dcada::wire {
namespace {

namespace fs = std::filesystem;

// one UDP datagram on 127.0.0.1 from port `from` to port `to`
void Send(std::uint16_t from, std::uint16_t to, std::size_t size) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(fd, 0);
  const int one = 1;
  ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = htons(from);
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0) << "port " << from;
  a.sin_port = htons(to);
  const std::vector<char> payload(size, 'x');
  EXPECT_EQ(
      ::sendto(fd, payload.data(), payload.size(), 0, reinterpret_cast<sockaddr*>(&a), sizeof a),
      static_cast<ssize_t>(size));
  ::close(fd);
}

TEST(LiveCapture, DomainFilterTakesDestinationPortsOnlyAndStatsAreWritten) {
  const fs::path dir = fs::path(::testing::TempDir()) / "dcada_live_capture_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const int domain = 201;  // ports 57650-57899, no run of the test suite uses it
  const auto first = static_cast<std::uint16_t>(7400 + 250 * domain);
  std::unique_ptr<LiveCapture> capture;
  try {
    capture = std::make_unique<LiveCapture>("lo", DomainFilter(domain), dir / "c.pcap");
  } catch (const std::exception& e) {
    GTEST_SKIP() << "no live capture here (needs root or CAP_NET_RAW): " << e.what();
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  Send(first + 11, 9, 10);           // from the domain's range to a foreign port: not ours
  Send(40001, first + 12, 20);       // to the domain: ours
  Send(first + 13, first + 14, 30);  // within the domain: ours
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const CaptureStats s = capture->Stop();
  EXPECT_EQ(s.frames, 2U);
  EXPECT_EQ(s.ps_drop, 0U);
  EXPECT_EQ(s.direction, "inout");
  const auto read = ReadCaptureStats(dir / "c.pcap");
  ASSERT_TRUE(read);
  EXPECT_EQ(read->frames, 2U);
  EXPECT_EQ(read->filter, DomainFilter(domain));
  const CaptureFile f = ReadCaptureFile(dir / "c.pcap");
  ASSERT_EQ(f.datagrams.size(), 2U);
  EXPECT_EQ(f.datagrams[0].dst_port, first + 12);
  EXPECT_EQ(f.datagrams[1].payload.size(), 30U);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace dcada::wire
