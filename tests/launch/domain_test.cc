// the domain chooser: skips ids whose RTPS ports are bound or that another launcher holds
#include "common/launch/domain.h"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <optional>

#include "tests/config/temp_dir.h"

namespace dcada::launch {
namespace {

using config::test::TempDir;

// a UDP socket bound to 127.0.0.1:port while alive
class BoundPort {
 public:
  explicit BoundPort(int port) : fd_(::socket(AF_INET, SOCK_DGRAM, 0)) {
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<std::uint16_t>(port));
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    bound_ = ::bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) == 0;
  }
  ~BoundPort() { ::close(fd_); }
  BoundPort(const BoundPort&) = delete;
  BoundPort& operator=(const BoundPort&) = delete;
  bool bound() const { return bound_; }

 private:
  int fd_;
  bool bound_ = false;
};

TEST(DomainTest, PortsFollowTheRtpsDefaults) {
  EXPECT_EQ(DiscoveryUnicastPort(0, 0), 7410);
  EXPECT_EQ(UserUnicastPort(0, 0), 7411);
  EXPECT_EQ(DiscoveryUnicastPort(1, 2), 7400 + 250 + 10 + 4);
  EXPECT_EQ(UserUnicastPort(kMaxDomainId, 15), 7400 + 250 * 232 + 11 + 30);
  EXPECT_LT(UserUnicastPort(kMaxDomainId, 15), 65536);
}

TEST(DomainTest, SkipsAnIdWhosePortIsBound) {
  TempDir tmp;
  DomainChoiceOptions opts;
  opts.lock_dir = tmp.path();
  // a free id to start from, then its participant-index-3 discovery port taken
  const DomainChoice free = ChooseDomain(opts);
  const int d = free.domain;
  ASSERT_GE(d, opts.low);
  ASSERT_LE(d, opts.high);
  EXPECT_TRUE(DomainPortsFree(d, 6));
  for (const int port : {DiscoveryUnicastPort(d, 0), UserUnicastPort(d, 3)}) {
    const BoundPort taken(port);
    ASSERT_TRUE(taken.bound()) << port;
    EXPECT_FALSE(DomainPortsFree(d, 6));
    opts.first = d;
    opts.lock_dir = tmp.path() / "other";  // not the lock: the port alone makes it skip
    const DomainChoice next = ChooseDomain(opts);
    EXPECT_NE(next.domain, d);
    EXPECT_GE(next.skipped, 1);
    EXPECT_GE(next.domain, opts.low);
    EXPECT_LE(next.domain, opts.high);
  }
}

TEST(DomainTest, SkipsAnIdAnotherLauncherHolds) {
  TempDir tmp;
  DomainChoiceOptions opts;
  opts.lock_dir = tmp.path();
  std::optional<DomainChoice> first = ChooseDomain(opts);
  EXPECT_TRUE(first->lock.held());
  opts.first = first->domain;
  const DomainChoice second = ChooseDomain(opts);
  EXPECT_NE(second.domain, first->domain);
  const int held = first->domain;
  first.reset();  // released
  EXPECT_TRUE(DomainLock::TryAcquire(tmp.path(), held).has_value());
}

TEST(DomainTest, WrapsAroundAndRejectsBadRanges) {
  TempDir tmp;
  DomainChoiceOptions opts;
  opts.lock_dir = tmp.path();
  opts.low = 200;
  opts.high = 201;
  opts.first = 5;  // outside the range: still within it after wrapping
  const DomainChoice c = ChooseDomain(opts);
  EXPECT_TRUE(c.domain == 200 || c.domain == 201) << c.domain;
  opts.high = 233;
  EXPECT_THROW(ChooseDomain(opts), std::invalid_argument);
  opts.low = 10;
  opts.high = 9;
  EXPECT_THROW(ChooseDomain(opts), std::invalid_argument);
}

}  // namespace
}  // namespace dcada::launch
