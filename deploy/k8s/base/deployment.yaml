apiVersion: apps/v1
kind: Deployment
metadata:
  name: atelier
spec:
  replicas: 3
  strategy:
    rollingUpdate:
      maxUnavailable: 0  # a new pod is ready before an old one drains
      maxSurge: 1
  selector:
    matchLabels:
      app.kubernetes.io/component: server
  template:
    metadata:
      labels:
        app.kubernetes.io/component: server
      annotations:
        # For Prometheus (and the adapter behind the HPA): atelier_queue_depth and the rest.
        prometheus.io/scrape: "true"
        prometheus.io/port: "8080"
        prometheus.io/path: /metrics
    spec:
      # preStop (5 s) + --drain-delay (5 s) + --grace (30 s, the longest render is
      # --timeout-ms 30 s) + 10 s to spare. docs/DEPLOY.md explains each step.
      terminationGracePeriodSeconds: 50
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
        seccompProfile:
          type: RuntimeDefault
      containers:
        - name: atelier
          image: atelier:latest  # docker/Dockerfile; set your registry's name in an overlay
          args: ["serve"]
          ports:
            - name: http
              containerPort: 8080
          env:
            - name: ATELIER_HOST
              value: "0.0.0.0"
            - name: ATELIER_PORT
              value: "8080"
            - name: ATELIER_MODELS
              value: /models
            - name: ATELIER_DATA_DIR
              value: /var/lib/atelier/data
            - name: ATELIER_WORKERS  # one per core on llvmpipe (docs/DEPLOY.md, sizing)
              value: "2"
            - name: ATELIER_TIMEOUT_MS
              value: "30000"
            - name: ATELIER_DRAIN_DELAY  # equal to the preStop sleep below
              value: "5"
            - name: ATELIER_GRACE
              value: "30"
            - name: ATELIER_INSTANCE  # X-Atelier-Instance: the pod's name
              valueFrom:
                fieldRef:
                  fieldPath: metadata.name
            - name: ATELIER_QUIET
              value: "false"
            # The API's bearer token, from a Secret when one exists (kubectl create secret
            # generic atelier-token --from-literal=token=...): the probes answer without it,
            # so pods become ready either way; needed for uploads on a non-loopback host.
            - name: ATELIER_TOKEN
              valueFrom:
                secretKeyRef: {name: atelier-token, key: token, optional: true}
            # Prometheus (the annotations' scraper) sends no token: /metrics stays open to it.
            # The port must be reachable by the scraper and the balancer only.
            - name: ATELIER_METRICS_WITHOUT_TOKEN
              value: "true"
            - name: XDG_CACHE_HOME  # Mesa's shader cache, on the writable /tmp
              value: /tmp/cache
          # Warm-up (each worker renders every style) before any traffic: up to 60 s.
          startupProbe:
            httpGet: {path: /api/v1/health/ready, port: http}
            periodSeconds: 2
            failureThreshold: 30
          readinessProbe:
            httpGet: {path: /api/v1/health/ready, port: http}
            periodSeconds: 2
            failureThreshold: 1
            successThreshold: 1
          livenessProbe:
            httpGet: {path: /api/v1/health/live, port: http}
            periodSeconds: 10
            timeoutSeconds: 3
            failureThreshold: 3
          lifecycle:
            preStop:
              # Serve on while the endpoint's removal reaches every node's proxy and the
              # ingress; then SIGTERM starts --drain-delay.
              exec:
                command: ["sleep", "5"]
          resources:
            requests:
              cpu: "2"
              memory: 1Gi
            limits:
              # The server's bound with default flags is 2 GB (docs/RELIABILITY.md).
              memory: 2560Mi
          securityContext:
            readOnlyRootFilesystem: true
            allowPrivilegeEscalation: false
            capabilities:
              drop: ["ALL"]
          volumeMounts:
            - name: models
              mountPath: /models
              readOnly: true
            - name: data
              mountPath: /var/lib/atelier/data
            - name: tmp
              mountPath: /tmp
      volumes:
        - name: models  # the catalogue, read-only, shared by every pod
          persistentVolumeClaim:
            claimName: atelier-models
            readOnly: true
        - name: data  # uploads, shared read-write (ReadWriteMany): content-addressed, atomic
          persistentVolumeClaim:
            claimName: atelier-data
        - name: tmp
          emptyDir:
            sizeLimit: 1Gi
