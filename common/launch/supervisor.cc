#include "common/launch/supervisor.h"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <stdexcept>
#include <string_view>
#include <thread>

namespace dcada::launch {

std::int64_t UnixMillis() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}
namespace {

double Seconds(const timeval& t) {
  return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_usec) * 1e-6;
}

// closes a descriptor on scope exit
class Fd {
 public:
  explicit Fd(int fd = -1) : fd_(fd) {}
  ~Fd() { Close(); }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int get() const { return fd_; }
  void Close() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

 private:
  int fd_;
};

void WriteAll(int fd, std::string_view text) {
  while (!text.empty()) {
    const ssize_t n = ::write(fd, text.data(), text.size());
    if (n <= 0) return;
    text.remove_prefix(static_cast<std::size_t>(n));
  }
}

// in the forked child, before exec: only async-signal-safe calls. Reports errno on `report`.
[[noreturn]] void ExecChild(char* const* argv, int log_fd, int null_fd, int report, pid_t parent) {
  ::setpgid(0, 0);
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) ::_exit(127);  // the parent died before prctl
  // default dispositions and an empty mask, whatever the supervisor had
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  sigemptyset(&dfl.sa_mask);
  for (const int s : {SIGINT, SIGTERM, SIGHUP, SIGPIPE, SIGQUIT, SIGCHLD}) {
    ::sigaction(s, &dfl, nullptr);
  }
  sigset_t none;
  sigemptyset(&none);
  ::sigprocmask(SIG_SETMASK, &none, nullptr);
  if (::dup2(null_fd, STDIN_FILENO) < 0 || ::dup2(log_fd, STDOUT_FILENO) < 0 ||
      ::dup2(log_fd, STDERR_FILENO) < 0) {
    const int err = errno;
    WriteAll(report, std::string_view(reinterpret_cast<const char*>(&err), sizeof err));
    ::_exit(127);
  }
  ::execv(argv[0], argv);
  const int err = errno;
  WriteAll(report, std::string_view(reinterpret_cast<const char*>(&err), sizeof err));
  ::_exit(127);
}

}  // namespace

std::string SignalName(int signal) {
  const char* abbrev = sigabbrev_np(signal);
  if (abbrev == nullptr) return "signal " + std::to_string(signal);
  std::string name = "SIG";
  return name.append(abbrev);
}

std::string ChildResult::Describe() const {
  switch (state) {
    case ChildState::kRunning:
      return "running";
    case ChildState::kExited:
      return "exited with status " + std::to_string(exit_code);
    case ChildState::kSignaled: {
      std::string text = "killed by " + SignalName(term_signal);
      if (killed || stopped) text.append(" (sent by the launcher)");
      return text;
    }
  }
  return "unknown";
}

Supervisor::~Supervisor() { StopAll(kStopGrace, kPollInterval); }

std::size_t Supervisor::Start(const ChildSpec& spec) {
  if (spec.argv.empty()) throw std::invalid_argument(spec.name + ": empty command line");
  // an ignored SIGCHLD (inherited through exec) would reap children before wait4 sees them
  struct sigaction chld {};
  if (::sigaction(SIGCHLD, nullptr, &chld) == 0 && chld.sa_handler == SIG_IGN) {
    chld.sa_handler = SIG_DFL;
    ::sigaction(SIGCHLD, &chld, nullptr);
  }
  const Fd log(::open(spec.log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644));
  if (log.get() < 0) {
    throw std::runtime_error(spec.name + ": cannot open log " + spec.log_path.string() + ": " +
                             std::strerror(errno));
  }
  const Fd null_in(::open("/dev/null", O_RDONLY | O_CLOEXEC));
  int report[2];
  if (null_in.get() < 0 || ::pipe2(report, O_CLOEXEC) != 0) {
    throw std::runtime_error(spec.name + ": " + std::strerror(errno));
  }
  const Fd report_read(report[0]);
  Fd report_write(report[1]);

  // argv as C strings, built before fork: the child must not allocate
  std::vector<char*> argv;
  std::vector<std::string> args = spec.argv;
  argv.reserve(args.size() + 1);
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(spec.name + ": fork: " + std::strerror(errno));
  if (pid == 0) ExecChild(argv.data(), log.get(), null_in.get(), report[1], parent);
  ::setpgid(pid, pid);  // also here, so that signals to the group work at once

  Child child{spec, {}, std::chrono::steady_clock::now()};
  child.result.name = spec.name;
  child.result.pid = pid;
  children_.push_back(std::move(child));
  const std::size_t index = children_.size() - 1;

  // the report pipe closes on exec; data on it is the errno of a failed exec
  report_write.Close();
  int err = 0;
  ssize_t n = 0;
  do {
    n = ::read(report_read.get(), &err, sizeof err);
  } while (n < 0 && errno == EINTR);
  if (n == static_cast<ssize_t>(sizeof err)) {
    Reap(&children_[index], /*block=*/true);
    std::string message =
        spec.name + ": cannot execute " + spec.argv[0] + ": " + std::strerror(err);
    WriteAll(log.get(), std::string("error: ").append(message).append("\n"));
    throw std::runtime_error(message);
  }
  return index;
}

bool Supervisor::Reap(Child* child, bool block) {
  int status = 0;
  rusage usage{};
  pid_t r = 0;
  do {
    r = ::wait4(child->result.pid, &status, block ? 0 : WNOHANG, &usage);
  } while (r < 0 && errno == EINTR);
  if (r == 0) return false;
  ChildResult& res = child->result;
  if (r < 0) {  // reaped elsewhere: gone, with no status to tell
    res.state = ChildState::kExited;
    res.exit_code = -1;
    return true;
  }
  if (WIFEXITED(status)) {
    res.state = ChildState::kExited;
    res.exit_code = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    res.state = ChildState::kSignaled;
    res.term_signal = WTERMSIG(status);
  } else {
    return false;  // stopped or continued: still there
  }
  res.user_cpu_s = Seconds(usage.ru_utime);
  res.system_cpu_s = Seconds(usage.ru_stime);
  res.max_rss_mib = static_cast<double>(usage.ru_maxrss) / 1024.0;  // KiB on Linux
  res.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - child->started).count();
  res.reaped_unix_ms = UnixMillis();
  // whatever the child left in its group goes with it
  ::kill(-res.pid, SIGKILL);
  return true;
}

void Supervisor::Signal(Child* child, int signal) {
  if (::kill(-child->result.pid, signal) != 0) ::kill(child->result.pid, signal);
}

std::vector<std::size_t> Supervisor::Poll() {
  std::vector<std::size_t> reaped;
  for (std::size_t i = 0; i < children_.size(); ++i) {
    if (children_[i].result.running() && Reap(&children_[i], /*block=*/false)) {
      reaped.push_back(i);
    }
  }
  return reaped;
}

std::size_t Supervisor::running() const {
  std::size_t n = 0;
  for (const Child& c : children_) n += c.result.running() ? 1U : 0U;
  return n;
}

std::vector<std::size_t> Supervisor::StopAll(std::chrono::milliseconds grace,
                                             std::chrono::milliseconds poll_interval) {
  std::vector<std::size_t> stopped;
  for (std::size_t i = 0; i < children_.size(); ++i) {
    if (!children_[i].result.running()) continue;
    stopped.push_back(i);
    children_[i].result.stopped = true;
    Signal(&children_[i], SIGTERM);
  }
  const auto deadline = std::chrono::steady_clock::now() + grace;
  while (running() > 0 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(poll_interval);
    Poll();
  }
  for (Child& c : children_) {
    if (!c.result.running()) continue;
    c.result.killed = true;
    Signal(&c, SIGKILL);
    Reap(&c, /*block=*/true);
  }
  return stopped;
}

}  // namespace dcada::launch
