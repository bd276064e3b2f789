<?xml version="1.0" encoding="UTF-8"?>
<!-- dcada transport profile 'loopback': loopback unicast only, no injected loss.
     Each process creates its domain from this text with the run's domain id (docs/DISTRIBUTED.md). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <Peers>
        <Peer Address="127.0.0.1"/>
      </Peers>
      <!-- without this, processes on loopback never discover each other (Cyclone 0.10.2) -->
      <ParticipantIndex>auto</ParticipantIndex>
      <!-- six processes per run plus observers (tests, tools): headroom without flooding -->
      <MaxAutoParticipantIndex>15</MaxAutoParticipantIndex>
    </Discovery>
  </Domain>
</CycloneDDS>
