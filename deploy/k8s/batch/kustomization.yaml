# A catalogue batch as an Indexed Job: shard K of N on pod K.
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
labels:
  - pairs:
      app.kubernetes.io/name: atelier
      app.kubernetes.io/component: batch
    includeSelectors: false
    includeTemplates: true
resources:
  - job.yaml
  - pvc.yaml
# The Job's completions is the number of shards: as many pods at once and --shard-count the
# same, so that no shard is left out or done twice.
replacements:
  - source:
      kind: Job
      name: atelier-thumbnails
      fieldPath: spec.completions
    targets:
      - select:
          kind: Job
          name: atelier-thumbnails
        fieldPaths:
          - spec.parallelism
          - spec.template.spec.containers.[name=batch].env.[name=SHARD_COUNT].value
# By digest, as in the overlays.
images:
  - name: atelier
    newName: registry.example.com/atelier
    digest: sha256:0000000000000000000000000000000000000000000000000000000000000000
