# The Atelier service: Deployment, Service, PodDisruptionBudget, HorizontalPodAutoscaler.
# Build an overlay, not this: kubectl kustomize deploy/k8s/overlays/cpu (or gpu).
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
labels:
  - pairs:
      app.kubernetes.io/name: atelier
    includeSelectors: true
resources:
  - deployment.yaml
  - service.yaml
  - pdb.yaml
  - hpa.yaml
