#include "common/wire/live_capture.h"

#include <fcntl.h>
#include <pcap/pcap.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "common/core/atomic_file.h"

namespace dcada::wire {
namespace {

std::int64_t NowUnixMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace

struct LiveCapture::Handles {
  pcap_t* pcap = nullptr;
  pcap_dumper_t* dumper = nullptr;
  ~Handles() {
    if (dumper != nullptr) pcap_dump_close(dumper);
    if (pcap != nullptr) pcap_close(pcap);
  }
};

std::string DomainFilter(int domain) {
  const int first = 7400 + 250 * domain;
  // a later IPv4 fragment carries no UDP header, so no port: take every one (the reassembly
  // sets aside those whose first fragment the filter did not take)
  return std::string("udp dst portrange ")
      .append(std::to_string(first))
      .append("-")
      .append(std::to_string(first + 249))
      .append(" or (udp and ip[6:2] & 0x1fff != 0)");
}

nlohmann::ordered_json CaptureStats::ToJson() const {
  return {
      {"interface", interface},       {"filter", filter},       {"direction", direction},
      {"buffer_bytes", buffer_bytes}, {"frames", frames},       {"ps_recv", ps_recv},
      {"ps_drop", ps_drop},           {"ps_ifdrop", ps_ifdrop}, {"start_unix_ms", start_unix_ms},
      {"stop_unix_ms", stop_unix_ms}};
}

CaptureStats CaptureStats::FromJson(const nlohmann::json& j, const std::string& where) {
  CaptureStats s;
  try {
    s.interface = j.at("interface").get<std::string>();
    s.filter = j.at("filter").get<std::string>();
    s.direction = j.at("direction").get<std::string>();
    s.buffer_bytes = j.at("buffer_bytes").get<std::uint64_t>();
    s.frames = j.at("frames").get<std::uint64_t>();
    s.ps_recv = j.at("ps_recv").get<std::uint64_t>();
    s.ps_drop = j.at("ps_drop").get<std::uint64_t>();
    s.ps_ifdrop = j.at("ps_ifdrop").get<std::uint64_t>();
    s.start_unix_ms = j.at("start_unix_ms").get<std::int64_t>();
    s.stop_unix_ms = j.at("stop_unix_ms").get<std::int64_t>();
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(where + ": " + e.what());
  }
  return s;
}

std::vector<std::pair<std::string, std::filesystem::path>> CaptureFiles(
    const std::vector<std::string>& interfaces, const std::filesystem::path& dir) {
  if (interfaces.empty() || interfaces == std::vector<std::string>{"lo"}) {
    return {{"lo", dir / "capture.pcap"}};
  }
  std::vector<std::pair<std::string, std::filesystem::path>> out;
  for (const std::string& iface : interfaces) {
    if (iface.empty() || iface.find('/') != std::string::npos) {
      throw std::invalid_argument("--capture: '" + iface + "' is no interface name");
    }
    for (const auto& [seen, file] : out) {
      if (seen == iface) throw std::invalid_argument("--capture: " + iface + " given twice");
    }
    out.emplace_back(iface, dir / ("capture-" + iface + ".pcap"));
  }
  return out;
}

std::filesystem::path CaptureStatsPath(const std::filesystem::path& pcap) {
  return std::filesystem::path(pcap).replace_extension(".json");
}

std::optional<CaptureStats> ReadCaptureStats(const std::filesystem::path& pcap) {
  const auto path = CaptureStatsPath(pcap);
  std::ifstream in(path);
  if (!in) return std::nullopt;
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path.string() + ": " + e.what());
  }
  return CaptureStats::FromJson(j, path.string());
}

LiveCapture::LiveCapture(const std::string& interface, const std::string& filter,
                         const std::filesystem::path& path, const CaptureOptions& options)
    : handles_(std::make_unique<Handles>()), path_(path), stall_ms_(options.stall_ms) {
  std::array<char, PCAP_ERRBUF_SIZE> err{};
  auto fail = [&](const std::string& what, const char* detail) {
    throw std::runtime_error(
        std::string("capture on ").append(interface).append(": ").append(what).append(detail));
  };
  handles_->pcap = pcap_create(interface.c_str(), err.data());
  if (handles_->pcap == nullptr) fail("", err.data());
  pcap_set_snaplen(handles_->pcap, 65535);
  pcap_set_timeout(handles_->pcap, 50);  // ms: how soon Stop() is noticed
  pcap_set_buffer_size(handles_->pcap, static_cast<int>(options.buffer_bytes));
  if (const int rc = pcap_activate(handles_->pcap); rc < 0) {
    fail(rc == PCAP_ERROR_PERM_DENIED ? "permission denied (needs root or CAP_NET_RAW): " : "",
         pcap_geterr(handles_->pcap));
  }
  // Linux's lo shows each packet once, as incoming (libpcap skips the outgoing copy), so
  // "outgoing only" would see nothing there
  const bool out_only = options.outgoing_only.value_or(interface != "lo");
  if (out_only && pcap_setdirection(handles_->pcap, PCAP_D_OUT) != 0) {
    fail("capturing outgoing frames only: ", pcap_geterr(handles_->pcap));
  }
  bpf_program program{};
  if (pcap_compile(handles_->pcap, &program, filter.c_str(), 1, PCAP_NETMASK_UNKNOWN) != 0) {
    fail(std::string("filter '").append(filter).append("': "), pcap_geterr(handles_->pcap));
  }
  const int set = pcap_setfilter(handles_->pcap, &program);
  pcap_freecode(&program);
  if (set != 0) fail("setting the filter: ", pcap_geterr(handles_->pcap));
  handles_->dumper = pcap_dump_open(handles_->pcap, path.c_str());
  if (handles_->dumper == nullptr) fail(path.string().append(": "), pcap_geterr(handles_->pcap));
  // child processes started meanwhile (dcada launch) must not inherit the socket or the file
  ::fcntl(pcap_get_selectable_fd(handles_->pcap), F_SETFD, FD_CLOEXEC);
  ::fcntl(fileno(pcap_dump_file(handles_->dumper)), F_SETFD, FD_CLOEXEC);
  stats_.interface = interface;
  stats_.filter = filter;
  stats_.direction = out_only ? "out" : "inout";
  stats_.buffer_bytes = options.buffer_bytes;
  stats_.start_unix_ms = NowUnixMs();
  thread_ = std::thread([this] {
    if (stall_ms_ > 0) std::this_thread::sleep_for(std::chrono::milliseconds(stall_ms_));
    pcap_pkthdr* header = nullptr;
    const u_char* data = nullptr;
    while (!stop_.load()) {
      const int rc = pcap_next_ex(handles_->pcap, &header, &data);
      if (rc == 1) {
        pcap_dump(reinterpret_cast<u_char*>(handles_->dumper), header, data);
        frames_.fetch_add(1);
      } else if (rc < 0) {
        break;
      }
    }
  });
}

LiveCapture::~LiveCapture() {
  try {
    Stop();
  } catch (const std::exception&) {  // NOLINT(bugprone-empty-catch): a destructor must not throw
  }
}

CaptureStats LiveCapture::Stop() {
  if (handles_->dumper == nullptr) return stats_;  // stopped before
  stop_.store(true);
  // wakes a pcap_next_ex blocked without traffic (libpcap 1.10 wakes its poll)
  pcap_breakloop(handles_->pcap);
  if (thread_.joinable()) thread_.join();
  // the kernel's counts first, then every frame still in the buffer: all the kernel passed
  // and did not drop is then in the file (ps_recv counts the dropped frames too)
  pcap_stat ps{};
  if (pcap_stats(handles_->pcap, &ps) == 0) {
    stats_.ps_recv = ps.ps_recv;
    stats_.ps_drop = ps.ps_drop;
    stats_.ps_ifdrop = ps.ps_ifdrop;
  }
  std::array<char, PCAP_ERRBUF_SIZE> err{};
  if (pcap_setnonblock(handles_->pcap, 1, err.data()) == 0) {
    pcap_pkthdr* header = nullptr;
    const u_char* data = nullptr;
    int rc = 0;
    while ((rc = pcap_next_ex(handles_->pcap, &header, &data)) != 0) {
      if (rc == 1) {
        pcap_dump(reinterpret_cast<u_char*>(handles_->dumper), header, data);
        frames_.fetch_add(1);
      } else if (rc != PCAP_ERROR_BREAK) {
        break;
      }
    }
  }
  pcap_dump_close(handles_->dumper);
  handles_->dumper = nullptr;
  stats_.frames = frames_.load();
  stats_.stop_unix_ms = NowUnixMs();
  core::WriteFileAtomic(CaptureStatsPath(path_), stats_.ToJson().dump(2).append("\n"));
  return stats_;
}

}  // namespace dcada::wire
