<?xml version="1.0" encoding="UTF-8"?>
<!-- Template: hexnav's services on separate hosts (docs/deploy.md). Copy it to every host, set
     the interface that faces the other hosts and list every host's address as a peer (the host's
     own address may stay in the list). Discovery is unicast: no multicast leaves the host, which
     is what flight networks and most radios want. Placeholders: @IFACE@, @PEER_1@.. (hexnav's
     own multi-host test, tests/dds/netns_mission.sh, fills them in). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="@IFACE@"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>32</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="@PEER_1@"/>
        <Peer address="@PEER_2@"/>
        <Peer address="@PEER_3@"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
