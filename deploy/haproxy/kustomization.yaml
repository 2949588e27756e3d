# The balancer's ConfigMap from haproxy.cfg beside it, unchanged: the shipped config is the one
# tests/fleet/fleet_test.py runs. Included by deploy/k8s/base (its Deployment mounts it).
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
configMapGenerator:
  - name: atelier-balancer
    files:
      - haproxy.cfg
