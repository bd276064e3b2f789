#pragma once
// The run journal (docs/FAULTS.md §Journal): what a stopped or crashed run resumes from, in
// DIR/journal/, written as the run goes, for both runtimes.
//   reports.jsonl      every logged RolloutReport, exactly, in log order
//   checkpoints.jsonl  every checkpoint the coordinator sent, with the byte lengths of
//                      episodes.jsonl and reports.jsonl at it
//   robot<i>/<k>.ckpt  robot i's state at checkpoint k (RobotAgent::Restore), the newest two
// and DIR/episodes.jsonl grows by the lines of EpisodesJsonl as they become final.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/core/journal_paths.h"
#include "common/protocol/messages.h"
#include "common/sim/params.h"
#include "coordinator/run_log.h"

namespace dcada::results {

using core::JournalDir;
using core::RobotCheckpointFile;

/// One line of checkpoints.jsonl.
struct JournalCheckpoint {
  coord::CheckpointRecord record;
  std::uint64_t episodes_bytes = 0;  ///< the length of episodes.jsonl at the checkpoint
  std::uint64_t reports_bytes = 0;   ///< the length of reports.jsonl at the checkpoint
};

/// Where a run resumes: checkpoint 0 is the start (nothing kept).
struct ResumePoint {
  JournalCheckpoint at;
  std::vector<protocol::RolloutReport> reports;  ///< logged before it, in log order
  std::uint64_t reports_after = 0;               ///< reports journaled after it (work to redo)
  std::uint64_t steps_after = 0;                 ///< their steps
};

/// The newest checkpoint of DIR's journal that the coordinator and every one of `robots`
/// robots recorded, with the reports before it; checkpoint 0 when there is none (or no
/// journal). Throws std::runtime_error naming the file when a journal file is damaged.
ResumePoint FindResumePoint(const std::filesystem::path& run_dir, int robots);

/// Keeps DIR's journal and episodes.jsonl up to date with the coordinator's log: call Update
/// after every message the coordinator handled. Lines are written (write(2)) at once, so a
/// killed process loses nothing it logged; files are fsync'ed at every checkpoint and at most
/// `sync_seconds` after a line. At a checkpoint the files are synced before its line is
/// written, so a recorded checkpoint's data is durable.
class RunJournalWriter {
 public:
  /// From the start (`resume` null: the journal is emptied) or from a resume point (the files
  /// are cut back to their lengths at it, later checkpoints forgotten).
  RunJournalWriter(const std::filesystem::path& run_dir, sim::EnvKind kind,
                   const ResumePoint* resume, double sync_seconds = 1.0);
  ~RunJournalWriter();
  RunJournalWriter(const RunJournalWriter&) = delete;
  RunJournalWriter& operator=(const RunJournalWriter&) = delete;

  void Update(const coord::RunLog& log);
  /// The run ended: the last decision line, then everything synced.
  void Finish(const coord::RunLog& log);

 private:
  struct File;
  void WriteRollout(const coord::RunLog& log, std::size_t k);
  void FlushDecision(const coord::RunLog& log);
  void Sync();

  std::filesystem::path dir_;
  sim::EnvKind kind_;
  double sync_seconds_;
  std::unique_ptr<File> episodes_, reports_, checkpoints_;
  std::size_t rollouts_ = 0;            // rollouts written
  std::size_t checkpoints_n_ = 0;       // checkpoints written
  std::int64_t pending_decision_ = -1;  // a decision whose line follows its last rollout
  double last_sync_ = 0.0;
  bool dirty_ = false;
};

}  // namespace dcada::results
