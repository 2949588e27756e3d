# Each pod renders its shard: the shards are disjoint and together the whole batch, decided by
# a hash of each model's path (no coordinator). A rerun or a retried index resumes: outputs
# whose job is unchanged are skipped.
apiVersion: batch/v1
kind: Job
metadata:
  name: atelier-thumbnails
spec:
  completionMode: Indexed
  # The number of shards, the one value to set: kustomization.yaml copies it to parallelism
  # and to --shard-count (SHARD_COUNT below).
  completions: 8
  parallelism: 1  # replaced by completions
  backoffLimitPerIndex: 2  # Kubernetes 1.29+: a failed shard is retried on its own
  maxFailedIndexes: 2
  # A batch that hangs (a stuck volume) is stopped after 6 h; a rerun resumes where it was.
  # Raise it for a catalogue that takes longer.
  activeDeadlineSeconds: 21600
  # The finished Job and its pods (and their logs) are kept a day, then deleted.
  ttlSecondsAfterFinished: 86400
  template:
    spec:
      restartPolicy: Never
      automountServiceAccountToken: false
      enableServiceLinks: false
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
        seccompProfile:
          type: RuntimeDefault
      containers:
        - name: batch
          image: atelier  # pinned by digest in kustomization.yaml
          # JOB_COMPLETION_INDEX is set by Kubernetes in every pod of an Indexed Job.
          args: ["batch", "--models", "/models/**/*.glb", "--styles", "cel,pencil,phong",
                 "--views", "front,iso,left,top", "--size", "512x512",
                 "-o", "/out/{model}/{style}-{view}.webp",
                 "--shard-index", "$(JOB_COMPLETION_INDEX)", "--shard-count", "$(SHARD_COUNT)"]
          env:
            - name: SHARD_COUNT
              value: "1"  # replaced by completions
            - name: XDG_CACHE_HOME
              value: /tmp/cache
          resources:
            requests:
              cpu: "2"
              memory: 1Gi
              ephemeral-storage: 1Gi
            limits:
              memory: 2Gi
              ephemeral-storage: 2Gi  # /tmp (1Gi) and the log
          securityContext:
            readOnlyRootFilesystem: true
            allowPrivilegeEscalation: false
            capabilities:
              drop: ["ALL"]
          volumeMounts:
            - name: models
              mountPath: /models
              readOnly: true
            - name: out
              mountPath: /out
            - name: tmp
              mountPath: /tmp
      volumes:
        - name: models
          persistentVolumeClaim:
            claimName: atelier-models
            readOnly: true
        - name: out  # shared by every shard (ReadWriteMany)
          persistentVolumeClaim:
            claimName: atelier-thumbnails
        - name: tmp
          emptyDir:
            sizeLimit: 1Gi
