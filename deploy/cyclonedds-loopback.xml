<?xml version="1.0" encoding="utf-8"?>
<!--
  Cyclone DDS configuration for evo on one machine: tests, `evo run`, a laptop demo.
  Checked against Cyclone DDS 0.10.2 (Debian cyclonedds-dev / libddsc0debian).

  Use:  export CYCLONEDDS_URI=file://$PWD/deploy/cyclonedds-loopback.xml
        (every evo process and every DDS tool, e.g. ddsperf, must use the same file)

  What it does and why:
  - Interfaces/NetworkInterface lo: only the loopback interface carries DDS traffic and only
    127.0.0.1 is advertised to other participants. Without it Cyclone picks the first
    non-loopback interface and multicasts on the LAN.
  - AllowMulticast false: loopback cannot multicast; discovery goes unicast to the Peers.
  - ParticipantIndex auto + MaxAutoParticipantIndex 120: with unicast discovery every
    participant on the host needs its own index (its own port pair); the default limit of 9
    stops the 11th process ("Failed to find a free participant index"). 120 holds a
    coordinator, a monitor and ~100 workers or test processes. Each index costs discovery
    packets to every index up to the limit, so do not raise it needlessly.
  - Peers 127.0.0.1: where SPDP announcements go (all indices on this host).
  - Discovery/LeaseDuration 2 s: the participant lease this process asks the others to
    apply to it. A kill -9'd worker stops renewing it, so the coordinator sees the
    participant, its readers and writers (and their liveliness) disappear within about 2 s
    instead of the default 10 s; its leased tasks go back to the queue that much sooner.
    Cyclone renews the lease automatically (SPDP and PMD messages) well inside it.
  - Sockets: Cyclone 0.10 binds its UDP sockets to the wildcard address, but with only lo
    selected it advertises and sends only 127.0.0.1 locators; see deploy/README.md.
-->
<CycloneDDS xmlns="https://cdds.io/config"
            xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
            xsi:schemaLocation="https://cdds.io/config https://raw.githubusercontent.com/eclipse-cyclonedds/cyclonedds/releases/0.10.x/etc/cyclonedds.xsd">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>120</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
      <LeaseDuration>2 s</LeaseDuration>
    </Discovery>
    <!-- WriteBatch: evo's task and result writers send once per burst (transport/writer.hpp
         flush()); every other writer flushes each sample. Measured: coordinator CPU per
         trivial evaluation 40 -> 23 us on this 2-core machine under load. -->
    <Internal>
      <WriteBatch>true</WriteBatch>
      <!-- MaxSampleSize: evo's largest message (limits::kMaxMessageBytes, 64 MiB, in
           algorithms/input_limits.hpp) plus its envelope; a larger sample is dropped by
           Cyclone before it is reassembled, never allocated. -->
      <MaxSampleSize>67174400 B</MaxSampleSize>
    </Internal>
  </Domain>
</CycloneDDS>
