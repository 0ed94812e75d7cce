<?xml version="1.0" encoding="UTF-8"?>
<!-- hitch's default Cyclone DDS configuration: every process on this machine, over the
     loopback interface only. lo has no MULTICAST flag here, so discovery is unicast to
     127.0.0.1: each participant takes an index and probes the ports of indices 0..32.
     Used when CYCLONEDDS_URI is unset; docs/dds.md says how to run across machines. -->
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
