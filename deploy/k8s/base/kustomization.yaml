# The Atelier service: the balancer (HAProxy: Deployment, Service `atelier`, its ConfigMap from
# deploy/haproxy) in front of the server pods (Deployment, headless Service, PDB, HPA), their
# volumes and network policies. Build an overlay, not this: kubectl kustomize
# deploy/k8s/overlays/cpu (or gpu); the overlays pin the images by digest.
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
# The name label on every object and pod, but not written into selectors: a selector here
# names the pods it means in full, and the network policies' selectors of other apps'
# pods (Prometheus, kube-dns) must stay as they are.
labels:
  - pairs:
      app.kubernetes.io/name: atelier
    includeSelectors: false
    includeTemplates: true
resources:
  - deployment.yaml
  - service.yaml
  - pdb.yaml
  - hpa.yaml
  - pvc.yaml
  - networkpolicy.yaml
  - balancer.yaml
  - ../../haproxy
