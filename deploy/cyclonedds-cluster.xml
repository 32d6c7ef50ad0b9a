<?xml version="1.0" encoding="utf-8"?>
<!--
  Cyclone DDS configuration for evo across hosts with unicast discovery: a lab cluster,
  cloud VMs, any network without multicast. Checked against Cyclone DDS 0.10.2.

  Use (on every host, for every evo process):
    export EVO_PEERS=node1,node2,10.0.0.7      # every host that runs evo processes
    export EVO_DDS_INTERFACE=eth0              # the interface facing the other hosts
    export CYCLONEDDS_URI=file:///etc/evo/cyclonedds-cluster.xml
    evo worker ...

  Placeholders: Cyclone expands ${NAME} and ${NAME:-default} (sh rules: an empty value
  takes the default) in every value of this file when a process starts. The variables:
    EVO_PEERS          comma-separated host names or addresses of all hosts (this one may be
                       in the list too); one Peer element expands to all of them.
                       Default: localhost, which only finds processes on this host.
    EVO_DDS_INTERFACE  network interface name to use; it must exist (presence_required).
                       Default: eth0.
    EVO_DDS_MAX_INDEX  highest participant index on one host, i.e. the number of evo
                       processes one host may run, minus one. Default: 32.
    EVO_DDS_LEASE      participant lease: how soon a dead process is noticed by the others.
                       Default: 5 s (longer than on loopback, to ride out network hiccups).
  To add peers without touching the environment, Cyclone also merges several sources:
    CYCLONEDDS_URI='file:///etc/evo/cyclonedds-cluster.xml,<Discovery><Peers><Peer address="node9"/></Peers></Discovery>'
  appends node9 to the list.

  Why each element:
  - AllowMulticast false: discovery by the Peers list only, so it works where multicast is
    blocked (most clouds, many switches) and never leaks onto other subnets.
  - ParticipantIndex auto: unicast discovery needs each process on a host to have its own
    port pair; announcements go to every index up to MaxAutoParticipantIndex on every peer,
    so keep that limit near the number of processes per host.
  - Ports: domain 0 uses UDP 7410 + 2 i (discovery) and 7411 + 2 i (data) for index i;
    open 7400-7500/udp between the hosts (for EVO_DDS_MAX_INDEX up to 44).
  - Behind NAT (Docker bridge, Kubernetes without host networking) also set
    General/ExternalNetworkAddress to the address the other hosts can reach.
-->
<CycloneDDS xmlns="https://cdds.io/config"
            xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
            xsi:schemaLocation="https://cdds.io/config https://raw.githubusercontent.com/eclipse-cyclonedds/cyclonedds/releases/0.10.x/etc/cyclonedds.xsd">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="${EVO_DDS_INTERFACE:-eth0}"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>${EVO_DDS_MAX_INDEX:-32}</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="${EVO_PEERS:-localhost}"/>
      </Peers>
      <LeaseDuration>${EVO_DDS_LEASE:-5 s}</LeaseDuration>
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
