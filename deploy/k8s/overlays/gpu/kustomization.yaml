# NVIDIA GPU nodes: one GPU a pod through the NVIDIA device plugin, more workers, the EGL
# device chosen (ATELIER_EGL_DEVICE; the GPU the plugin gives the pod is device 0).
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
resources:
  - ../../base
components:
  - ../../components/prometheus-operator
# By digest, as in overlays/cpu.
images:
  - name: atelier
    newName: registry.example.com/atelier
    digest: sha256:0000000000000000000000000000000000000000000000000000000000000000
  - name: haproxy
    newName: docker.io/library/haproxy
    digest: sha256:0000000000000000000000000000000000000000000000000000000000000000
patches:
  - path: gpu-patch.yaml
