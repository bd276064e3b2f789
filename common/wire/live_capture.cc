#include "common/wire/live_capture.h"

#include <fcntl.h>
#include <pcap/pcap.h>

#include <array>
#include <cstdio>
#include <stdexcept>

namespace dcada::wire {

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
  return std::string("udp portrange ")
      .append(std::to_string(first))
      .append("-")
      .append(std::to_string(first + 249));
}

LiveCapture::LiveCapture(const std::string& interface, const std::string& filter,
                         const std::filesystem::path& path)
    : handles_(std::make_unique<Handles>()) {
  std::array<char, PCAP_ERRBUF_SIZE> err{};
  auto fail = [&](const std::string& what, const char* detail) {
    throw std::runtime_error(
        std::string("capture on ").append(interface).append(": ").append(what).append(detail));
  };
  handles_->pcap = pcap_create(interface.c_str(), err.data());
  if (handles_->pcap == nullptr) fail("", err.data());
  pcap_set_snaplen(handles_->pcap, 65535);
  pcap_set_timeout(handles_->pcap, 50);  // ms: how soon Stop() is noticed
  pcap_set_buffer_size(handles_->pcap, 16 << 20);
  if (const int rc = pcap_activate(handles_->pcap); rc < 0) {
    fail(rc == PCAP_ERROR_PERM_DENIED ? "permission denied (needs root or CAP_NET_RAW): " : "",
         pcap_geterr(handles_->pcap));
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
  thread_ = std::thread([this] {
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

LiveCapture::~LiveCapture() { Stop(); }

std::uint64_t LiveCapture::Stop() {
  stop_.store(true);
  // wakes a pcap_next_ex blocked without traffic (libpcap 1.10 wakes its poll)
  if (handles_->pcap != nullptr) pcap_breakloop(handles_->pcap);
  if (thread_.joinable()) thread_.join();
  if (handles_->dumper != nullptr) {
    pcap_dump_close(handles_->dumper);
    handles_->dumper = nullptr;
  }
  return frames_.load();
}

}  // namespace dcada::wire
