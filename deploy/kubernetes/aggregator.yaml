# seek-aggregator: one writer of one SQLite store, so a StatefulSet of one with its own volume
# (the store is WAL with synchronous=FULL, and acknowledges an outcome only once it is durable).
# The Service is a ClusterIP, not headless: DDS discovery goes to an address that stays when the
# pod is rescheduled (cyclonedds.yaml).
apiVersion: apps/v1
kind: StatefulSet
metadata:
  name: seek-aggregator
  namespace: seek
  labels: &labels
    app.kubernetes.io/name: seek-aggregator
    app.kubernetes.io/component: aggregator
    app.kubernetes.io/part-of: seek
spec:
  serviceName: seek-aggregator
  replicas: 1
  selector:
    matchLabels:
      app.kubernetes.io/name: seek-aggregator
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
        - name: seek-aggregator
          image: localhost/seek-aggregator:latest
          imagePullPolicy: IfNotPresent
          args: ["--listen", "0.0.0.0:50052", "--metrics", "0.0.0.0:9465",
                 "--db", "/var/lib/seek/aggregate.db", "--fleet", "seek",
                 "--dds-config", "/etc/seek/dds/aggregator.xml"]
          ports:
            - {name: grpc, containerPort: 50052, protocol: TCP}
            - {name: metrics, containerPort: 9465, protocol: TCP}
            - {name: dds-discovery, containerPort: 7410, protocol: UDP}
            - {name: dds-data, containerPort: 7411, protocol: UDP}
          readinessProbe:
            grpc: {port: 50052, service: seek.v1.Aggregator}
            periodSeconds: 5
          livenessProbe:
            grpc: {port: 50052}
            initialDelaySeconds: 5
            periodSeconds: 10
          resources:
            requests: {cpu: 250m, memory: 256Mi}
            limits: {cpu: "1", memory: 1Gi}
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities: {drop: [ALL]}
          volumeMounts:
            - {name: store, mountPath: /var/lib/seek}
            - {name: dds, mountPath: /etc/seek/dds, readOnly: true}
      volumes:
        - name: dds
          configMap: {name: seek-cyclonedds}
  volumeClaimTemplates:
    - metadata:
        name: store
      spec:
        accessModes: [ReadWriteOnce]
        resources:
          requests: {storage: 10Gi}
---
apiVersion: v1
kind: Service
metadata:
  name: seek-aggregator
  namespace: seek
  labels:
    app.kubernetes.io/name: seek-aggregator
    app.kubernetes.io/part-of: seek
spec:
  selector:
    app.kubernetes.io/name: seek-aggregator
  ports:
    - {name: grpc, port: 50052, targetPort: grpc, protocol: TCP}
    - {name: dds-discovery, port: 7410, targetPort: dds-discovery, protocol: UDP}
    - {name: dds-data, port: 7411, targetPort: dds-data, protocol: UDP}
