<?xml version="1.0" encoding="UTF-8"?>
<!-- dcada transport profile 'udp': runs across hosts (docs/DISTRIBUTED.md §Across hosts).
     No interface is pinned: Cyclone picks one, or transport.interface (dash-dash interface) does;
     multicast as Cyclone's default (on) unless transport.multicast says off, then peers are
     needed; the maximum message size stays below a 1500-byte MTU (1500 - 20 IPv4 - 8 UDP), so
     no datagram is IP-fragmented. Each process creates its domain from this text with the
     run's domain id; dcada adds the chosen interface, peers and multicast after it. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <MaxMessageSize>1472B</MaxMessageSize>
    </General>
    <Discovery>
      <!-- unicast peers are found on the ports of participant indices 0..15 -->
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>15</MaxAutoParticipantIndex>
    </Discovery>
  </Domain>
</CycloneDDS>
