# NVIDIA GPU nodes: one GPU a pod through the NVIDIA device plugin, more workers, the EGL
# device chosen (ATELIER_EGL_DEVICE; the GPU the plugin gives the pod is device 0).
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
resources:
  - ../../base
images:
  - name: atelier
    newName: registry.example.com/atelier
    newTag: "0.1.0"
patches:
  - path: gpu-patch.yaml
