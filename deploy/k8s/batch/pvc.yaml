# Where every shard writes its images (ReadWriteMany: the pods of the Job run on any node at
# once). Outputs are written under a temporary name and renamed. The models volume is the
# service's (deploy/k8s/base/pvc.yaml, atelier-models), in the same namespace.
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: atelier-thumbnails
spec:
  accessModes: [ReadWriteMany]
  resources:
    requests:
      storage: 100Gi
