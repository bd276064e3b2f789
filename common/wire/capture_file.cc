#include "common/wire/capture_file.h"

#include <pcap/pcap.h>

#include <algorithm>
#include <array>
#include <memory>
#include <stdexcept>
#include <string>

#include "common/wire/packet.h"

namespace dcada::wire {
namespace {

Datagram MakeDatagram(double time_s, const UdpView& udp) {
  Datagram d;
  d.time_s = time_s;
  d.src_port = udp.src_port;
  d.dst_port = udp.dst_port;
  d.payload.assign(udp.payload.begin(), udp.payload.end());
  return d;
}

}  // namespace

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
  Ipv4Reassembler reassembler;
  pcap_pkthdr* header = nullptr;
  const u_char* data = nullptr;
  int rc = 0;
  while ((rc = pcap_next_ex(handle.get(), &header, &data)) == 1) {
    ++out.frames;
    const double time_s =
        static_cast<double>(header->ts.tv_sec) + static_cast<double>(header->ts.tv_usec) * 1e-6;
    try {
      const std::optional<Ipv4View> ip = DecodeIpv4(out.link_type, Bytes(data, header->caplen));
      if (!ip || ip->protocol != kIpProtoUdp) {
        ++out.skipped_frames;
      } else if (!ip->IsFragment()) {
        out.datagrams.push_back(MakeDatagram(time_s, DecodeUdpPayload(ip->payload)));
      } else if (const auto whole = reassembler.Add(time_s, *ip)) {
        out.datagrams.push_back(MakeDatagram(time_s, DecodeUdpPayload(*whole)));
      }
    } catch (const WireError& e) {
      throw std::runtime_error(std::string(where)
                                   .append(": frame ")
                                   .append(std::to_string(out.frames))
                                   .append(": ")
                                   .append(e.what()));
    }
  }
  if (rc == PCAP_ERROR) {
    throw std::runtime_error(std::string(where).append(": ").append(pcap_geterr(handle.get())));
  }
  reassembler.Finish();
  out.fragments = reassembler.stats();
  out.sources.push_back({where, out.link_type, out.frames, out.datagrams.size()});
  return out;
}

CaptureFile ReadCaptureFiles(const std::vector<std::filesystem::path>& paths) {
  if (paths.size() == 1) return ReadCaptureFile(paths.front());
  CaptureFile out;
  for (const auto& path : paths) {
    CaptureFile one = ReadCaptureFile(path);
    if (out.sources.empty()) out.link_type = one.link_type;
    out.frames += one.frames;
    out.skipped_frames += one.skipped_frames;
    out.fragments += one.fragments;
    out.sources.push_back(one.sources.front());
    out.datagrams.insert(out.datagrams.end(), std::make_move_iterator(one.datagrams.begin()),
                         std::make_move_iterator(one.datagrams.end()));
  }
  std::stable_sort(out.datagrams.begin(), out.datagrams.end(),
                   [](const Datagram& a, const Datagram& b) { return a.time_s < b.time_s; });
  return out;
}

}  // namespace dcada::wire
