#pragma once
// Where a run directory keeps its journal (docs/FAULTS.md §Journal), for every process.

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace dcada::core {

inline std::filesystem::path JournalDir(const std::filesystem::path& run_dir) {
  return run_dir / "journal";
}

/// journal/robot<i>/<checkpoint>.ckpt: robot i's state at a checkpoint.
inline std::filesystem::path RobotCheckpointFile(const std::filesystem::path& run_dir, int robot,
                                                 std::uint32_t checkpoint) {
  return JournalDir(run_dir) / ("robot" + std::to_string(robot)) /
         (std::to_string(checkpoint) + ".ckpt");
}

/// Writes robot `robot`'s state at `checkpoint` atomically (fsync, rename) and removes its
/// state of two checkpoints before: a resume needs the newest that every robot has.
void WriteRobotCheckpoint(const std::filesystem::path& run_dir, int robot, std::uint32_t checkpoint,
                          std::string_view state);

}  // namespace dcada::core
