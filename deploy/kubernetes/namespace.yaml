# Everything of one fleet lives in one namespace; the NetworkPolicy (network-policy.yaml) closes
# it to all traffic but what each role needs.
apiVersion: v1
kind: Namespace
metadata:
  name: seek
  labels:
    app.kubernetes.io/part-of: seek
