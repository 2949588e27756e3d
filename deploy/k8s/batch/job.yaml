# Each pod renders its shard: the shards are disjoint and together the whole batch, decided by
# a hash of each model's path (no coordinator). A rerun or a retried index resumes: outputs
# whose job is unchanged are skipped.
apiVersion: batch/v1
kind: Job
metadata:
  name: atelier-thumbnails
spec:
  completionMode: Indexed
  completions: 8
  parallelism: 8
  backoffLimitPerIndex: 2  # Kubernetes 1.29+: a failed shard is retried on its own
  maxFailedIndexes: 2
  template:
    spec:
      restartPolicy: Never
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
        seccompProfile:
          type: RuntimeDefault
      containers:
        - name: batch
          image: atelier:latest
          # JOB_COMPLETION_INDEX is set by Kubernetes in every pod of an Indexed Job.
          args: ["batch", "--models", "/models/**/*.glb", "--styles", "cel,pencil,phong",
                 "--views", "front,iso,left,top", "--size", "512x512",
                 "-o", "/out/{model}/{style}-{view}.webp",
                 "--shard-index", "$(JOB_COMPLETION_INDEX)", "--shard-count", "8"]
          env:
            - name: XDG_CACHE_HOME
              value: /tmp/cache
          resources:
            requests:
              cpu: "2"
              memory: 1Gi
            limits:
              memory: 2Gi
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
          emptyDir: {}
