# seek-planner: stateless, so a Deployment that the HorizontalPodAutoscaler scales on CPU
# (planning is CPU-bound). Agents balance over its pods on the client side: the headless Service
# resolves to every ready pod, and seek-agent --planner dns:///seek-planner.seek.svc.cluster.local:50051
# balances round robin over what it resolves to.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: seek-planner
  namespace: seek
  labels: &labels
    app.kubernetes.io/name: seek-planner
    app.kubernetes.io/component: planner
    app.kubernetes.io/part-of: seek
spec:
  replicas: 2
  selector:
    matchLabels:
      app.kubernetes.io/name: seek-planner
  template:
    metadata:
      labels: *labels
    spec:
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        seccompProfile: {type: RuntimeDefault}
      containers:
        - name: seek-planner
          image: localhost/seek-planner:latest
          imagePullPolicy: IfNotPresent
          args: ["--listen", "0.0.0.0:50051", "--metrics", "0.0.0.0:9464", "--grace", "20"]
          ports:
            - {name: grpc, containerPort: 50051, protocol: TCP}
            - {name: metrics, containerPort: 9464, protocol: TCP}
          # gRPC health (grpc.health.v1), served by every seek service.
          readinessProbe:
            grpc: {port: 50051, service: seek.v1.Planner}
            periodSeconds: 5
          livenessProbe:
            grpc: {port: 50051}
            initialDelaySeconds: 5
            periodSeconds: 10
            failureThreshold: 3
          resources:
            requests: {cpu: 500m, memory: 256Mi}
            limits: {cpu: "2", memory: 1Gi}
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities: {drop: [ALL]}
      # Calls in flight finish (--grace) before the pod is gone.
      terminationGracePeriodSeconds: 30
---
apiVersion: v1
kind: Service
metadata:
  name: seek-planner
  namespace: seek
  labels:
    app.kubernetes.io/name: seek-planner
    app.kubernetes.io/part-of: seek
spec:
  clusterIP: None  # headless: DNS answers every ready pod, for client-side balancing
  selector:
    app.kubernetes.io/name: seek-planner
  ports:
    - {name: grpc, port: 50051, targetPort: grpc, protocol: TCP}
---
apiVersion: autoscaling/v2
kind: HorizontalPodAutoscaler
metadata:
  name: seek-planner
  namespace: seek
  labels:
    app.kubernetes.io/name: seek-planner
    app.kubernetes.io/part-of: seek
spec:
  scaleTargetRef:
    apiVersion: apps/v1
    kind: Deployment
    name: seek-planner
  minReplicas: 2
  maxReplicas: 10
  metrics:
    - type: Resource
      resource:
        name: cpu
        target: {type: Utilization, averageUtilization: 70}
