# CPU nodes: Mesa's llvmpipe, two render workers a pod (one a core).
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
resources:
  - ../../base
components:
  - ../../components/prometheus-operator
# Images by digest, never a tag that can move: put your build's digest here (`docker buildx
# imagetools inspect`, `crane digest`) at each release. The zeros are a placeholder that no
# registry serves; deploy.manifests checks that every image is pinned this way.
images:
  - name: atelier
    newName: registry.example.com/atelier
    digest: sha256:0000000000000000000000000000000000000000000000000000000000000000
  - name: haproxy
    newName: docker.io/library/haproxy  # 2.6, the version the fleet test runs
    digest: sha256:0000000000000000000000000000000000000000000000000000000000000000
