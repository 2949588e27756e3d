# The server's volumes. Sizes and classes are the cluster's to choose: set storageClassName in
# an overlay (a patch) where the default class does not offer the access mode.
#
# The catalogue, read by every pod (ReadOnlyMany): bind it to the volume that holds the models
# (volumeName, or a selector), or fill it once from a pod that mounts it read-write.
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: atelier-models
spec:
  accessModes: [ReadOnlyMany]
  resources:
    requests:
      storage: 100Gi
---
# Uploads, written by any pod and read by all (ReadWriteMany: NFS, CephFS, EFS, Filestore...).
# An upload is published by one rename() of its hidden folder onto its content hash, which
# cannot replace a published folder: the filesystem must rename folders atomically, which
# object-store FUSE drivers (gcsfuse, s3fs, blobfuse) do not. With --allow-upload the server
# checks this at start-up and exits naming the directory (docs/DEPLOY.md, "Shared models").
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: atelier-data
spec:
  accessModes: [ReadWriteMany]
  resources:
    requests:
      storage: 50Gi
