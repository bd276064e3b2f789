#include "common/wire/capture_file.h"

#include <pcap/pcap.h>

#include <memory>
#include <stdexcept>
#include <string>

#include "common/wire/packet.h"

namespace dcada::wire {

CaptureFile ReadCaptureFile(const std::filesystem::path& path) {
  std::array<char, PCAP_ERRBUF_SIZE> err{};
  std::unique_ptr<pcap_t, decltype(&pcap_close)> handle(pcap_open_offline(path.c_str(), err.data()),
                                                        &pcap_close);
  const std::string where = path.string();
  if (!handle) throw std::runtime_error(std::string(where).append(": ").append(err.data()));
  CaptureFile out;
  out.link_type = pcap_datalink(handle.get());
  if (!SupportedLinkType(out.link_type)) {
    throw std::runtime_error(std::string(where)
                                 .append(": unsupported link type ")
                                 .append(std::to_string(out.link_type)));
  }
  pcap_pkthdr* header = nullptr;
  const u_char* data = nullptr;
  int rc = 0;
  while ((rc = pcap_next_ex(handle.get(), &header, &data)) == 1) {
    ++out.frames;
    std::optional<UdpView> udp;
    try {
      udp = DecodeUdp(out.link_type, Bytes(data, header->caplen));
    } catch (const WireError& e) {
      throw std::runtime_error(std::string(where)
                                   .append(": frame ")
                                   .append(std::to_string(out.frames))
                                   .append(": ")
                                   .append(e.what()));
    }
    if (!udp) {
      ++out.skipped_frames;
      continue;
    }
    Datagram d;
    d.time_s =
        static_cast<double>(header->ts.tv_sec) + static_cast<double>(header->ts.tv_usec) * 1e-6;
    d.src_port = udp->src_port;
    d.dst_port = udp->dst_port;
    d.payload.assign(udp->payload.begin(), udp->payload.end());
    out.datagrams.push_back(std::move(d));
  }
  if (rc == PCAP_ERROR) {
    throw std::runtime_error(std::string(where).append(": ").append(pcap_geterr(handle.get())));
  }
  return out;
}

}  // namespace dcada::wire
