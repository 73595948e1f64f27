# Cyclone DDS for a cluster: no multicast (most CNIs drop it), discovery by unicast to listed
# peers. Agents list the aggregator's Service: a ClusterIP that stays put when the aggregator's
# pod is rescheduled with a new address, so their periodic announcements reach the new pod and it
# answers with its own locators. The aggregator is the one participant in its pod, index 0, so
# its discovery port is 7410 (RTPS: 7400 + 250 x domain 0 + 10 + 2 x index).
apiVersion: v1
kind: ConfigMap
metadata:
  name: seek-cyclonedds
  namespace: seek
  labels:
    app.kubernetes.io/part-of: seek
data:
  agent.xml: |
    <CycloneDDS xmlns="https://cdds.io/config">
      <Domain Id="any">
        <General><AllowMulticast>false</AllowMulticast></General>
        <Discovery>
          <ParticipantIndex>auto</ParticipantIndex>
          <MaxAutoParticipantIndex>40</MaxAutoParticipantIndex>
          <Peers>
            <Peer Address="seek-aggregator.seek.svc.cluster.local"/>
          </Peers>
        </Discovery>
      </Domain>
    </CycloneDDS>
  aggregator.xml: |
    <CycloneDDS xmlns="https://cdds.io/config">
      <Domain Id="any">
        <General><AllowMulticast>false</AllowMulticast></General>
        <Discovery>
          <ParticipantIndex>0</ParticipantIndex>
          <Peers><Peer Address="localhost"/></Peers>
        </Discovery>
      </Domain>
    </CycloneDDS>
