# Simulated robot cells (seek-agent beside seek-sim in one pod) for a fleet without robots: a
# StatefulSet, so each cell keeps its name (its robot id) and its journal across restarts. A
# real cell's agent runs on the robot's own PC beside the KRC, outside the cluster; it needs the
# same two things: the planners' name and the aggregator's Service.
apiVersion: apps/v1
kind: StatefulSet
metadata:
  name: seek-cell
  namespace: seek
  labels: &labels
    app.kubernetes.io/name: seek-cell
    app.kubernetes.io/component: cell
    app.kubernetes.io/part-of: seek
spec:
  serviceName: seek-cell
  replicas: 3
  podManagementPolicy: Parallel
  selector:
    matchLabels:
      app.kubernetes.io/name: seek-cell
  template:
    metadata:
      labels: *labels
    spec:
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
        seccompProfile: {type: RuntimeDefault}
      containers:
        - name: seek-cell
          image: localhost/seek-cell:latest
          imagePullPolicy: IfNotPresent
          env:
            - name: SEEK_ROBOT_ID
              valueFrom: {fieldRef: {fieldPath: metadata.name}}
            - {name: SEEK_FLEET, value: seek}
            - {name: SEEK_DDS_CONFIG, value: /etc/seek/dds/agent.xml}
            - {name: SEEK_SIM_ARGS, value: "--trials 100 --start-centre 0,0.004 --start-radius 0.002"}
          args: ["--robot-id", "$(SEEK_ROBOT_ID)",
                 "--planner", "dns:///seek-planner.seek.svc.cluster.local:50051",
                 "--planner-patience", "120", "--skill", "/etc/seek/skill/skill.json"]
          resources:
            requests: {cpu: "1", memory: 256Mi}
            limits: {cpu: "1", memory: 512Mi}
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities: {drop: [ALL]}
          volumeMounts:
            - {name: journal, mountPath: /var/lib/seek}
            - {name: dds, mountPath: /etc/seek/dds, readOnly: true}
            - {name: skill, mountPath: /etc/seek/skill, readOnly: true}
      volumes:
        - name: dds
          configMap: {name: seek-cyclonedds}
        # kubectl -n seek create configmap seek-skill --from-file=skill.json=skill.json
        - name: skill
          configMap: {name: seek-skill}
  volumeClaimTemplates:
    - metadata:
        name: journal
      spec:
        accessModes: [ReadWriteOnce]
        resources:
          requests: {storage: 1Gi}
---
apiVersion: v1
kind: Service
metadata:
  name: seek-cell
  namespace: seek
  labels:
    app.kubernetes.io/name: seek-cell
    app.kubernetes.io/part-of: seek
spec:
  clusterIP: None  # the StatefulSet's governing Service: stable pod names
  selector:
    app.kubernetes.io/name: seek-cell
  ports:
    - {name: dds-data, port: 7411, protocol: UDP}
