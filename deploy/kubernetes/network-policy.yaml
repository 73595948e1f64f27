# Nothing reaches a seek pod but what its role needs; each policy names the peers and ports.
# DDS (RTPS over UDP, domain 0): discovery and data on 7400-7491 (7400 + 10 + 2 x up to 40
# participant indices, + 1). gRPC: the planner on 50051, the aggregator on 50052. Clients
# (seekctl, dashboards) are pods labelled app.kubernetes.io/component: client; Prometheus is
# expected in a namespace labelled seek.io/monitoring: "true".
apiVersion: networking.k8s.io/v1
kind: NetworkPolicy
metadata:
  name: default-deny
  namespace: seek
spec:
  podSelector: {}
  policyTypes: [Ingress, Egress]
---
# Every pod may resolve names (the planners' headless Service, the aggregator's).
apiVersion: networking.k8s.io/v1
kind: NetworkPolicy
metadata:
  name: dns
  namespace: seek
spec:
  podSelector: {}
  policyTypes: [Egress]
  egress:
    - to:
        - namespaceSelector: {matchLabels: {kubernetes.io/metadata.name: kube-system}}
          podSelector: {matchLabels: {k8s-app: kube-dns}}
      ports:
        - {port: 53, protocol: UDP}
        - {port: 53, protocol: TCP}
---
# Planners: PlanSearch from cells and clients, metrics from monitoring; they call nothing.
apiVersion: networking.k8s.io/v1
kind: NetworkPolicy
metadata:
  name: seek-planner
  namespace: seek
spec:
  podSelector: {matchLabels: {app.kubernetes.io/component: planner}}
  policyTypes: [Ingress]
  ingress:
    - from:
        - podSelector: {matchLabels: {app.kubernetes.io/component: cell}}
        - podSelector: {matchLabels: {app.kubernetes.io/component: client}}
      ports:
        - {port: 50051, protocol: TCP}
    - from:
        - namespaceSelector: {matchLabels: {seek.io/monitoring: "true"}}
      ports:
        - {port: 9464, protocol: TCP}
---
# The aggregator: telemetry from cells over DDS, the skill registry (GetSkill) from cells,
# statistics from clients, metrics from monitoring; it answers cells over DDS (acknowledgements).
apiVersion: networking.k8s.io/v1
kind: NetworkPolicy
metadata:
  name: seek-aggregator
  namespace: seek
spec:
  podSelector: {matchLabels: {app.kubernetes.io/component: aggregator}}
  policyTypes: [Ingress, Egress]
  ingress:
    - from:
        - podSelector: {matchLabels: {app.kubernetes.io/component: cell}}
      ports:
        - {port: 7400, endPort: 7491, protocol: UDP}
        - {port: 50052, protocol: TCP}
    - from:
        - podSelector: {matchLabels: {app.kubernetes.io/component: client}}
      ports:
        - {port: 50052, protocol: TCP}
    - from:
        - namespaceSelector: {matchLabels: {seek.io/monitoring: "true"}}
      ports:
        - {port: 9465, protocol: TCP}
  egress:
    - to:
        - podSelector: {matchLabels: {app.kubernetes.io/component: cell}}
      ports:
        - {port: 7400, endPort: 7491, protocol: UDP}
---
# Cells: plans from the planners, the registry and telemetry to the aggregator; DDS from the
# aggregator back (acknowledgements, discovery).
apiVersion: networking.k8s.io/v1
kind: NetworkPolicy
metadata:
  name: seek-cell
  namespace: seek
spec:
  podSelector: {matchLabels: {app.kubernetes.io/component: cell}}
  policyTypes: [Ingress, Egress]
  ingress:
    - from:
        - podSelector: {matchLabels: {app.kubernetes.io/component: aggregator}}
      ports:
        - {port: 7400, endPort: 7491, protocol: UDP}
  egress:
    - to:
        - podSelector: {matchLabels: {app.kubernetes.io/component: planner}}
      ports:
        - {port: 50051, protocol: TCP}
    - to:
        - podSelector: {matchLabels: {app.kubernetes.io/component: aggregator}}
      ports:
        - {port: 50052, protocol: TCP}
        - {port: 7400, endPort: 7491, protocol: UDP}
