#include "common/sim/params.h"

#include <array>
#include <string>

namespace dcada::sim {
namespace {
constexpr std::array<std::string_view, 3> kEnvNames = {"warehouse", "search_rescue", "mapping"};
}  // namespace

std::string_view EnvName(EnvKind kind) { return kEnvNames[static_cast<std::size_t>(kind)]; }

bool ParseEnvName(std::string_view name, EnvKind* kind) {
  for (std::size_t i = 0; i < kEnvNames.size(); ++i) {
    if (kEnvNames[i] == name) {
      *kind = static_cast<EnvKind>(i);
      return true;
    }
  }
  return false;
}

int ExtraDim(EnvKind kind) {
  switch (kind) {
    case EnvKind::kWarehouse:
      return 5;
    case EnvKind::kSearchRescue:
      return 3;
    case EnvKind::kMapping:
      return 2;
  }
  return 0;
}

std::string ObsLayout::Describe() const {
  auto seg = [](const char* name, int offset, int size) {
    return std::string(name) + "@" + std::to_string(offset) + "+" + std::to_string(size);
  };
  return std::string(EnvName(kind)) + ":" + seg("pos", pos_offset(), 2) + "," +
         seg("vel", vel_offset(), 2) + "," + seg("extra", extra_offset(), extra_dim) + "," +
         seg("lidar", lidar_offset(), kLidarOut) + "," + seg("rgb", rgb_offset(), kRgbOut) + "," +
         seg("depth", depth_offset(), kDepthOut);
}

std::uint64_t ObsLayout::Hash() const {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : Describe()) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

}  // namespace dcada::sim
