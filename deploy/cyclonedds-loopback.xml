<?xml version="1.0" encoding="UTF-8"?>
<!-- Loopback-only Cyclone DDS configuration: the default for every hexnav process, test and
     script. Loopback has no multicast, so discovery is unicast to 127.0.0.1 with automatic
     participant indices (docs/platform.md says why each setting is needed). The Internal
     settings repair a lost packet within about a millisecond (a 0.5 ms heartbeat) instead of Cyclone's default
     100 ms heartbeat, so lockstep keeps moving under loss (docs/dds.md#reliability-under-packet-loss);
     they are the built-in config's too (hexnav::dds::reliability_timing_xml). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>32</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
    <Internal>
      <HeartbeatInterval min="500 us" minsched="500 us" max="100 ms">500 us</HeartbeatInterval>
      <NackDelay>500 us</NackDelay>
      <AutoReschedNackDelay>100 ms</AutoReschedNackDelay>
    </Internal>
  </Domain>
</CycloneDDS>
