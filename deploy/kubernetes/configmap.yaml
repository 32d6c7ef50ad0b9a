# The Cyclone DDS configuration of deploy/cyclonedds-cluster.xml for pods: unicast discovery
# (most pod networks have no multicast) through the coordinator's headless Service, which
# resolves to the coordinator pod's address. Workers list only the coordinator as a peer;
# the coordinator answers every participant it hears from (a star).
apiVersion: v1
kind: ConfigMap
metadata:
  name: evo-dds
  labels: {app.kubernetes.io/name: evo}
data:
  cyclonedds.xml: |
    <?xml version="1.0" encoding="utf-8"?>
    <CycloneDDS xmlns="https://cdds.io/config">
      <Domain Id="any">
        <General>
          <Interfaces>
            <NetworkInterface name="${EVO_DDS_INTERFACE:-eth0}"/>
          </Interfaces>
          <AllowMulticast>false</AllowMulticast>
        </General>
        <Discovery>
          <ParticipantIndex>auto</ParticipantIndex>
          <MaxAutoParticipantIndex>${EVO_DDS_MAX_INDEX:-4}</MaxAutoParticipantIndex>
          <Peers>
            <Peer address="${EVO_PEERS:-evo-coordinator}"/>
          </Peers>
          <LeaseDuration>${EVO_DDS_LEASE:-5 s}</LeaseDuration>
        </Discovery>
        <Internal>
          <WriteBatch>true</WriteBatch>
        </Internal>
      </Domain>
    </CycloneDDS>
