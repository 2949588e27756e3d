# A catalogue batch as an Indexed Job: shard K of N on pod K.
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
resources:
  - job.yaml
images:
  - name: atelier
    newName: registry.example.com/atelier
    newTag: "0.1.0"
