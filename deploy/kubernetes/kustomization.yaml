# kubectl apply -k deploy/kubernetes    (after the images are in the cluster's registry and the
# seek-skill ConfigMap exists; see the README's Kubernetes section)
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
resources:
  - namespace.yaml
  - cyclonedds.yaml
  - planner.yaml
  - aggregator.yaml
  - cells.yaml
  - network-policy.yaml
