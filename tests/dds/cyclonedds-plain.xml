<?xml version="1.0" encoding="UTF-8"?>
<!-- A user's plain loopback config, for the DDS suite's "plain" runs (docs/dds.md#configuration-cyclone):
     lo only, no multicast, unicast discovery to 127.0.0.1, automatic participant indices with room
     for a fleet's processes, and Cyclone's own timing: no Internal section, as in the multi-host
     template (deploy/cyclonedds-multihost.xml). Lockstep must be as fast on it as on hexnav's own. -->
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
  </Domain>
</CycloneDDS>
