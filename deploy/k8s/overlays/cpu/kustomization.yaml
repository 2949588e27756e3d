# CPU nodes: Mesa's llvmpipe, two render workers a pod (one a core).
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
resources:
  - ../../base
images:
  - name: atelier
    newName: registry.example.com/atelier
    newTag: "0.1.0"
