<?xml version="1.0" encoding="UTF-8"?>
<!-- dcada transport profile 'lossy_5': loopback unicast only, 5 per cent of outgoing packets dropped in every process.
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
    <Internal>
      <!-- loss recovery in milliseconds, not Cyclone's default 100 ms: a reliable writer with
           unacknowledged samples heartbeats every 2 ms and a reader asks for what it misses
           at once (docs/WIRE.md, "Loss") -->
      <HeartbeatInterval min="1ms" minsched="1ms">2ms</HeartbeatInterval>
      <NackDelay>0ms</NackDelay>
      <Test>
        <!-- per mille of every outgoing packet of the process dropped before sendmsg -->
        <XmitLossiness>50</XmitLossiness>
      </Test>
    </Internal>
  </Domain>
</CycloneDDS>
