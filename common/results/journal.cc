#include "common/results/journal.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "common/results/results.h"

namespace dcada::results {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

[[noreturn]] void Fail(const fs::path& file, const std::string& why) {
  throw std::runtime_error(file.string() + ": " + why);
}

Json ReportJson(const protocol::RolloutReport& r) {
  // doubles round-trip exactly through nlohmann's shortest representation and strtod
  Json j;
  j["rollout"] = r.rollout_id;
  j["seed"] = r.episode_seed;
  j["steps"] = r.steps;
  j["max_steps"] = r.max_steps;
  j["done"] = r.done;
  j["success"] = r.success;
  j["ret"] = r.ret;
  j["discounted_ret"] = r.discounted_ret;
  j["prefix_discounted_ret"] = r.prefix_discounted_ret;
  j["progress"] = r.progress;
  j["delivered"] = r.delivered;
  j["picked_up"] = r.picked_up;
  j["collisions"] = r.collisions;
  j["found"] = r.found;
  j["rescued"] = r.rescued;
  j["rejected_moves"] = r.rejected_moves;
  j["explored_cells"] = r.explored_cells;
  j["health_rescued"] = r.health_rescued;
  j["coverage"] = r.coverage;
  j["dropped_messages"] = r.dropped_messages;
  return j;
}

protocol::RolloutReport ReportFromJson(const Json& j) {
  protocol::RolloutReport r;
  r.rollout_id = j.at("rollout").get<std::uint32_t>();
  r.episode_seed = j.at("seed").get<std::uint64_t>();
  r.steps = j.at("steps").get<std::int32_t>();
  r.max_steps = j.at("max_steps").get<std::int32_t>();
  r.done = j.at("done").get<bool>();
  r.success = j.at("success").get<bool>();
  r.ret = j.at("ret").get<double>();
  r.discounted_ret = j.at("discounted_ret").get<double>();
  r.prefix_discounted_ret = j.at("prefix_discounted_ret").get<double>();
  r.progress = j.at("progress").get<double>();
  r.delivered = j.at("delivered").get<std::int32_t>();
  r.picked_up = j.at("picked_up").get<std::int32_t>();
  r.collisions = j.at("collisions").get<std::int32_t>();
  r.found = j.at("found").get<std::int32_t>();
  r.rescued = j.at("rescued").get<std::int32_t>();
  r.rejected_moves = j.at("rejected_moves").get<std::int32_t>();
  r.explored_cells = j.at("explored_cells").get<std::int32_t>();
  r.health_rescued = j.at("health_rescued").get<double>();
  r.coverage = j.at("coverage").get<double>();
  r.dropped_messages = j.at("dropped_messages").get<std::uint32_t>();
  return r;
}

Json CheckpointJson(const JournalCheckpoint& c) {
  Json j;
  j["results_version"] = kResultsVersion;
  j["checkpoint"] = c.record.index;
  j["seq"] = c.record.seq;
  j["rollouts"] = c.record.rollouts;
  j["decisions"] = c.record.decisions;
  j["steps_used"] = c.record.steps_used;
  j["nominal_episodes"] = c.record.nominal_episodes;
  j["episodes_bytes"] = c.episodes_bytes;
  j["reports_bytes"] = c.reports_bytes;
  return j;
}

JournalCheckpoint CheckpointFromJson(const Json& j) {
  JournalCheckpoint c;
  c.record.index = j.at("checkpoint").get<std::uint32_t>();
  c.record.seq = j.at("seq").get<std::uint32_t>();
  c.record.rollouts = j.at("rollouts").get<std::uint64_t>();
  c.record.decisions = j.at("decisions").get<std::uint64_t>();
  c.record.steps_used = j.at("steps_used").get<std::uint64_t>();
  c.record.nominal_episodes = j.at("nominal_episodes").get<std::uint64_t>();
  c.episodes_bytes = j.at("episodes_bytes").get<std::uint64_t>();
  c.reports_bytes = j.at("reports_bytes").get<std::uint64_t>();
  return c;
}

// the complete lines of a JSON Lines file (a torn last line, from a kill, is not one)
std::vector<Json> ReadLines(const fs::path& file) {
  std::vector<Json> lines;
  std::ifstream in(file, std::ios::binary);
  if (!in) return lines;
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::size_t pos = 0;
  int number = 0;
  while (pos < text.size()) {
    const std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) break;
    ++number;
    try {
      lines.push_back(Json::parse(text.substr(pos, end - pos)));
    } catch (const std::exception& e) {
      Fail(file, "line " + std::to_string(number) + " is damaged: " + e.what());
    }
    pos = end + 1;
  }
  return lines;
}

}  // namespace

ResumePoint FindResumePoint(const fs::path& run_dir, int robots) {
  ResumePoint p;
  const fs::path journal = JournalDir(run_dir);
  const fs::path checkpoints = journal / "checkpoints.jsonl";
  const std::vector<Json> lines = ReadLines(checkpoints);
  for (auto it = lines.rbegin(); it != lines.rend(); ++it) {
    JournalCheckpoint c;
    try {
      c = CheckpointFromJson(*it);
    } catch (const std::exception& e) {
      Fail(checkpoints, std::string("a damaged checkpoint: ") + e.what());
    }
    // what was computed before the checkpoint must be what this build computes
    const int version = it->value("results_version", 1);
    if (version != kResultsVersion) {
      Fail(checkpoints, "checkpoint " + std::to_string(c.record.index) +
                            " was written by a build of results version " +
                            std::to_string(version) + ", this build is version " +
                            std::to_string(kResultsVersion) +
                            " and computes other results: the run cannot be resumed; run the "
                            "experiment again (--overwrite)");
    }
    bool all = true;
    for (int r = 0; r < robots && all; ++r) {
      all = fs::exists(RobotCheckpointFile(run_dir, r, c.record.index));
    }
    if (!all) continue;
    p.at = c;
    break;
  }
  const fs::path reports = journal / "reports.jsonl";
  const std::vector<Json> report_lines = ReadLines(reports);
  for (std::size_t k = 0; k < report_lines.size(); ++k) {
    protocol::RolloutReport r;
    try {
      r = ReportFromJson(report_lines[k]);
    } catch (const std::exception& e) {
      Fail(reports, "line " + std::to_string(k + 1) + " is damaged: " + e.what());
    }
    if (k < p.at.record.rollouts) {
      p.reports.push_back(r);
    } else {
      ++p.reports_after;
      p.steps_after += static_cast<std::uint64_t>(std::max(r.steps, 0));
    }
  }
  if (p.reports.size() < p.at.record.rollouts) {
    Fail(reports, "has " + std::to_string(p.reports.size()) + " reports, checkpoint " +
                      std::to_string(p.at.record.index) + " needs " +
                      std::to_string(p.at.record.rollouts));
  }
  return p;
}

// ---------------------------------------------------------------------------------------------

struct RunJournalWriter::File {
  fs::path path;
  int fd = -1;
  std::uint64_t bytes = 0;

  File(fs::path p, std::optional<std::uint64_t> keep) : path(std::move(p)) {
    fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) Fail(path, std::string("cannot open: ") + std::strerror(errno));
    const std::uint64_t size = keep.value_or(0);
    if (::ftruncate(fd, static_cast<off_t>(size)) != 0 ||
        ::lseek(fd, static_cast<off_t>(size), SEEK_SET) < 0) {
      Fail(path, std::string("cannot cut back: ") + std::strerror(errno));
    }
    bytes = size;
  }
  ~File() {
    if (fd >= 0) ::close(fd);
  }
  File(const File&) = delete;
  File& operator=(const File&) = delete;
  void Append(const std::string& text) {
    std::size_t done = 0;
    while (done < text.size()) {
      const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) Fail(path, std::string("cannot write: ") + std::strerror(errno));
      done += static_cast<std::size_t>(n);
    }
    bytes += text.size();
  }
  void Sync() const {
    if (::fsync(fd) != 0) Fail(path, std::string("cannot sync: ") + std::strerror(errno));
  }
};

RunJournalWriter::RunJournalWriter(const fs::path& run_dir, sim::EnvKind kind,
                                   const ResumePoint* resume, double sync_seconds)
    : dir_(run_dir), kind_(kind), sync_seconds_(sync_seconds) {
  const fs::path journal = JournalDir(run_dir);
  fs::create_directories(journal);
  const bool from_start = resume == nullptr || resume->at.record.index == 0;
  episodes_ =
      std::make_unique<File>(run_dir / "episodes.jsonl", from_start ? std::optional<std::uint64_t>{}
                                                                    : resume->at.episodes_bytes);
  reports_ =
      std::make_unique<File>(journal / "reports.jsonl", from_start ? std::optional<std::uint64_t>{}
                                                                   : resume->at.reports_bytes);
  // checkpoints.jsonl: the lines up to the resume point, rewritten
  std::string kept;
  if (!from_start) {
    for (const Json& j : ReadLines(journal / "checkpoints.jsonl")) {
      const JournalCheckpoint c = CheckpointFromJson(j);
      if (c.record.index > resume->at.record.index) break;
      kept.append(j.dump()).append("\n");
    }
    rollouts_ = resume->at.record.rollouts;
    checkpoints_n_ = resume->at.record.index;
  }
  checkpoints_ = std::make_unique<File>(journal / "checkpoints.jsonl", std::nullopt);
  checkpoints_->Append(kept);
  Sync();
  if (from_start) {
    // robot states of an earlier attempt are of no use
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(journal, ec)) {
      if (entry.is_directory() && entry.path().filename().string().rfind("robot", 0) == 0) {
        fs::remove_all(entry.path(), ec);
      }
    }
  }
  last_sync_ = Now();
}

RunJournalWriter::~RunJournalWriter() = default;

void RunJournalWriter::WriteRollout(const coord::RunLog& log, std::size_t k) {
  const coord::RolloutRecord& r = log.rollouts[k];
  // a decision's line follows its last rollout (EpisodesJsonl)
  if (pending_decision_ >= 0 && r.decision != pending_decision_) FlushDecision(log);
  episodes_->Append(RolloutLineText(kind_, r));
  reports_->Append(ReportJson(r.report).dump().append("\n"));
  if (r.decision >= 0) pending_decision_ = r.decision;
  dirty_ = true;
}

void RunJournalWriter::FlushDecision(const coord::RunLog& log) {
  if (pending_decision_ < 0) return;
  const auto d = static_cast<std::size_t>(pending_decision_);
  episodes_->Append(DecisionLineText(d, log.decisions[d]));
  pending_decision_ = -1;
}

void RunJournalWriter::Sync() {
  episodes_->Sync();
  reports_->Sync();
  checkpoints_->Sync();
  dirty_ = false;
  last_sync_ = Now();
}

void RunJournalWriter::Update(const coord::RunLog& log) {
  while (checkpoints_n_ < log.checkpoints.size()) {
    const coord::CheckpointRecord& c = log.checkpoints[checkpoints_n_];
    while (rollouts_ < c.rollouts) WriteRollout(log, rollouts_++);
    // nothing runs at a checkpoint: no later rollout belongs to an earlier decision
    FlushDecision(log);
    Sync();
    JournalCheckpoint jc;
    jc.record = c;
    jc.episodes_bytes = episodes_->bytes;
    jc.reports_bytes = reports_->bytes;
    checkpoints_->Append(CheckpointJson(jc).dump().append("\n"));
    checkpoints_->Sync();
    ++checkpoints_n_;
  }
  while (rollouts_ < log.rollouts.size()) WriteRollout(log, rollouts_++);
  if (dirty_ && Now() - last_sync_ >= sync_seconds_) Sync();
}

void RunJournalWriter::Finish(const coord::RunLog& log) {
  Update(log);
  FlushDecision(log);
  Sync();
}

}  // namespace dcada::results
