// Committed fingerprints of a few runs (fingerprints.txt beside this file): each line's run is
// made with the dcada tool (in process, or distributed for `launch`) and the FNV-1a hashes of
// its episodes.jsonl and of its summary.json without the timing fields and the policy path must
// equal the committed ones. A change that alters results on purpose regenerates the file with
//   DCADA_WRITE_FINGERPRINTS=1 build/tests/fingerprint/fingerprint_test
// and says so in its commit (docs/PERFORMANCE.md lists the documented changes); such a change
// also increments results::kResultsVersion, so that sweeps re-run their finished runs.
// DCADA_FINGERPRINT_BIN=DIR runs the dcada of another build (e.g. to fingerprint a baseline).
#include <gtest/gtest.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

const fs::path kFile = fs::path(DCADA_SOURCE_DIR) / "tests/fingerprint/fingerprints.txt";

struct Line {
  std::string episodes_hash;
  std::string summary_hash;
  std::string command;  // "run" or "launch"
  std::vector<std::string> flags;
};

std::string ReadFile(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string Fnv1a64(const std::string& bytes) {
  std::uint64_t h = 14695981039346656037ULL;
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ULL;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::vector<Line> ReadLines() {
  std::vector<Line> lines;
  std::ifstream in(kFile);
  std::string text;
  while (std::getline(in, text)) {
    if (text.empty() || text[0] == '#') continue;
    std::istringstream words(text);
    Line l;
    words >> l.episodes_hash >> l.summary_hash >> l.command;
    for (std::string w; words >> w;) l.flags.push_back(w);
    lines.push_back(l);
  }
  return lines;
}

// runs `dcada <command> <flags> --out dir` and returns its exit status
int RunDcada(const Line& l, const fs::path& dir) {
  const char* bin = std::getenv("DCADA_FINGERPRINT_BIN");
  std::vector<std::string> args{std::string(bin != nullptr ? bin : DCADA_BINARY_DIR) + "/dcada",
                                l.command};
  args.insert(args.end(), l.flags.begin(), l.flags.end());
  args.insert(args.end(), {"--out", dir.string(), "--log-level", "warn"});
  const fs::path log = dir.string() + ".log";
  const pid_t pid = fork();
  if (pid == 0) {
    std::FILE* f = std::freopen(log.c_str(), "w", stderr);
    if (f == nullptr || dup2(fileno(stderr), STDOUT_FILENO) < 0) _exit(127);
    std::vector<char*> argv;
    argv.reserve(args.size() + 1);
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  if (pid < 0 || waitpid(pid, &status, 0) != pid) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// summary.json without what measures time or names a path of this machine, and without the
// config hash (provenance of the inputs, not a result; it changes with results::kResultsVersion)
std::string ComparableSummary(const fs::path& file) {
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(ReadFile(file));
  for (const char* key : {"wall_seconds", "steps_per_second", "policy", "config_hash"}) {
    j.erase(key);
  }
  return j.dump();
}

class TempDir {
 public:
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "dcada-fp-XXXXXX").string();
    path_ = mkdtemp(tmpl.data());
  }
  ~TempDir() { fs::remove_all(path_); }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

TEST(Fingerprint, RunsGiveTheCommittedResults) {
  const std::vector<Line> lines = ReadLines();
  ASSERT_GE(lines.size(), 8U) << kFile;
  const bool write = std::getenv("DCADA_WRITE_FINGERPRINTS") != nullptr;
  TempDir tmp;
  std::ostringstream out;
  out << "# fnv1a64(episodes.jsonl) fnv1a64(summary.json less timing and policy path) command "
         "flags\n";
  for (std::size_t i = 0; i < lines.size(); ++i) {
    Line l = lines[i];
    std::string flags;
    for (const std::string& f : l.flags) flags += " " + f;
    SCOPED_TRACE(l.command + flags);
    const fs::path dir = tmp.path() / ("run" + std::to_string(i));
    ASSERT_EQ(RunDcada(l, dir), 0) << ReadFile(dir.string() + ".log");
    const std::string episodes = Fnv1a64(ReadFile(dir / "episodes.jsonl"));
    const std::string summary = Fnv1a64(ComparableSummary(dir / "summary.json"));
    if (!write) {
      EXPECT_EQ(episodes, l.episodes_hash) << "episodes.jsonl changed";
      EXPECT_EQ(summary, l.summary_hash) << "summary.json changed";
    }
    out << episodes << " " << summary << " " << l.command << flags << "\n";
  }
  if (write) {
    std::ofstream(kFile, std::ios::binary) << out.str();
    GTEST_SKIP() << "wrote " << kFile;
  }
}

}  // namespace
