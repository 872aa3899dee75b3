<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS for the tests (CYCLONEDDS_URI=file://.../tests/cyclonedds-loopback.xml): the
     loopback interface only, no multicast (lo has none), discovery by unicast to the participant
     indices on 127.0.0.1. Nothing leaves the machine. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="127.0.0.1"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
