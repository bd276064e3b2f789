#pragma once

#include <filesystem>
#include <optional>
#include <utility>

#include "common/launch/file_lock.h"

namespace dcada::launch {

/// The largest DDS domain id whose RTPS ports fit below 65536 (7400 + 250 x 232 + 249).
inline constexpr int kMaxDomainId = 232;

/// RTPS unicast ports of participant `index` in `domain` (DDSI defaults: PB 7400, DG 250,
/// PG 2, d1 10 for discovery, d3 11 for user traffic).
int DiscoveryUnicastPort(int domain, int index);
int UserUnicastPort(int domain, int index);

/// True when none of the discovery and user unicast ports of participant indices
/// 0..participants-1 of `domain` is bound on 127.0.0.1 or the wildcard address (tried by
/// binding a UDP socket to each and closing it again).
bool DomainPortsFree(int domain, int participants);

/// An exclusive advisory lock (a FileLock, with the holder's pid) on a file named after a
/// domain id in a directory shared by all dcada launchers of this machine; held until
/// destruction. Closes the gap between choosing an id and the processes binding its ports, when
/// two launchers start together.
class DomainLock {
 public:
  DomainLock() = default;

  /// The lock on `domain`, or nullopt when another process holds it. When the directory
  /// cannot be used at all the returned lock holds nothing (held() is false).
  static std::optional<DomainLock> TryAcquire(const std::filesystem::path& dir, int domain);
  /// The pid of the process holding the lock on `domain` in `dir`, when it wrote one.
  static std::optional<long> HolderPid(const std::filesystem::path& dir, int domain);
  bool held() const { return lock_.held(); }

 private:
  explicit DomainLock(FileLock lock) : lock_(std::move(lock)) {}
  FileLock lock_;
};

/// The lock file of `domain` in the lock directory `dir`: dir/domain-D-net<N>.lock, N the
/// inode of this process's network namespace (ports are per namespace: two namespaces of one
/// machine, e.g. a netns testbed, may use the same id at once).
std::filesystem::path DomainLockFile(const std::filesystem::path& dir, int domain);

/// Where the domain locks live by default: <temp dir>/dcada-domains.
std::filesystem::path DefaultLockDir();

/// The ids chosen automatically: their RTPS ports (7400 + 250 d + ...) stay below Linux's
/// ephemeral ports (32768 and up), where other processes' sender sockets live (ROS 2 advises
/// the same range).
inline constexpr int kAutoDomainLow = 0;
inline constexpr int kAutoDomainHigh = 101;

struct DomainChoiceOptions {
  int first = -1;            ///< the first id tried; -1: derived from the process id
  int low = kAutoDomainLow;  ///< ids tried: low..high, wrapping around from `first`
  int high = kAutoDomainHigh;
  int participants = 6;  ///< participant indices whose ports must be free
  std::filesystem::path lock_dir = DefaultLockDir();
};

struct DomainChoice {
  int domain = -1;
  DomainLock lock;
  int skipped = 0;  ///< ids passed over (ports in use or locked)
};

/// The first id from `first` (wrapping within [low, high]) whose ports are free and whose lock
/// this process gets. Throws std::runtime_error when every id is taken.
DomainChoice ChooseDomain(const DomainChoiceOptions& options = {});

}  // namespace dcada::launch
