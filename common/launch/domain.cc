#include "common/launch/domain.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <stdexcept>
#include <string>
#include <system_error>

namespace dcada::launch {
namespace {

constexpr int kPortBase = 7400;
constexpr int kDomainGain = 250;
constexpr int kParticipantGain = 2;

// true when a UDP socket can be bound to address:port right now
bool CanBind(in_addr_t address, int port) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return false;
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  addr.sin_addr.s_addr = htonl(address);
  const bool ok = ::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) == 0;
  ::close(fd);
  return ok;
}

}  // namespace

int DiscoveryUnicastPort(int domain, int index) {
  return kPortBase + kDomainGain * domain + 10 + kParticipantGain * index;
}

int UserUnicastPort(int domain, int index) {
  return kPortBase + kDomainGain * domain + 11 + kParticipantGain * index;
}

bool DomainPortsFree(int domain, int participants) {
  for (int i = 0; i < participants; ++i) {
    for (const int port : {DiscoveryUnicastPort(domain, i), UserUnicastPort(domain, i)}) {
      if (!CanBind(INADDR_LOOPBACK, port) || !CanBind(INADDR_ANY, port)) return false;
    }
  }
  return true;
}

std::filesystem::path DomainLockFile(const std::filesystem::path& dir, int domain) {
  struct stat ns {};
  const std::string net =
      ::stat("/proc/self/ns/net", &ns) == 0 ? "-net" + std::to_string(ns.st_ino) : "";
  return dir / ("domain-" + std::to_string(domain) + net + ".lock");
}

std::optional<DomainLock> DomainLock::TryAcquire(const std::filesystem::path& dir, int domain) {
  std::error_code ec;
  if (!std::filesystem::exists(dir, ec)) {
    std::filesystem::create_directories(dir, ec);
    // shared by every user of the machine, like /tmp itself
    std::filesystem::permissions(
        dir, std::filesystem::perms::all | std::filesystem::perms::sticky_bit, ec);
  }
  std::optional<FileLock> lock = FileLock::TryAcquire(DomainLockFile(dir, domain));
  if (!lock) return std::nullopt;
  return DomainLock(std::move(*lock));
}

std::optional<long> DomainLock::HolderPid(const std::filesystem::path& dir, int domain) {
  return FileLock::HolderPid(DomainLockFile(dir, domain));
}

std::filesystem::path DefaultLockDir() {
  std::error_code ec;
  std::filesystem::path tmp = std::filesystem::temp_directory_path(ec);
  if (ec) tmp = "/tmp";
  return tmp / "dcada-domains";
}

DomainChoice ChooseDomain(const DomainChoiceOptions& options) {
  if (options.low < 0 || options.high > kMaxDomainId || options.low > options.high) {
    throw std::invalid_argument("domain range " + std::to_string(options.low) + ".." +
                                std::to_string(options.high) + " is not within 0.." +
                                std::to_string(kMaxDomainId));
  }
  const int count = options.high - options.low + 1;
  const int first = options.first >= 0 ? options.first : static_cast<int>(::getpid());
  const int offset = ((first - options.low) % count + count) % count;
  DomainChoice choice;
  for (int k = 0; k < count; ++k) {
    const int domain = options.low + (offset + k) % count;
    // the lock first: a launcher holding it may not have started its processes yet
    std::optional<DomainLock> lock = DomainLock::TryAcquire(options.lock_dir, domain);
    if (lock && DomainPortsFree(domain, options.participants)) {
      choice.domain = domain;
      choice.lock = std::move(*lock);
      return choice;
    }
    ++choice.skipped;
  }
  throw std::runtime_error("no free DDS domain id in " + std::to_string(options.low) + ".." +
                           std::to_string(options.high) + " (all ports in use or locked)");
}

}  // namespace dcada::launch
