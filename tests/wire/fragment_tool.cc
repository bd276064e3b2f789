// dcada_wire_fragment IN.pcap OUT.pcap MTU [--reverse]: IPv4-fragments every frame of a
// loopback capture (DLT_EN10MB) that is longer than MTU, as a sending kernel would (tests of
// the reassembly; docs/WIRE.md §Decoding).
#include <cstdlib>
#include <iostream>
#include <string>

#include "tests/wire/pcap_fragmenter.h"

int main(int argc, char** argv) {
  if (argc < 4 || argc > 5 || (argc == 5 && std::string(argv[4]) != "--reverse")) {
    std::cerr << "usage: dcada_wire_fragment IN.pcap OUT.pcap MTU [--reverse]\n";
    return 2;
  }
  try {
    const auto n =
        dcada::wire::testing::FragmentPcap(argv[1], argv[2], std::stoul(argv[3]), argc == 5);
    std::cout << n.datagrams_fragmented << " datagrams into " << n.fragments << " fragments\n";
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
