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
      app.kubernetes.io/name: atelier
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
      # The server never calls the Kubernetes API: no token in the pod, no service links.
      automountServiceAccountToken: false
      enableServiceLinks: false
      # One pod a node and a zone as far as they go (the balancer's hash then loses one node's
      # share at most); soft, so that more pods than nodes still schedule. matchLabelKeys
      # (1.27+) counts the pods of one ReplicaSet, so a rolling update spreads the new ones.
      topologySpreadConstraints:
        - maxSkew: 1
          topologyKey: kubernetes.io/hostname
          whenUnsatisfiable: ScheduleAnyway
          labelSelector:
            matchLabels:
              app.kubernetes.io/name: atelier
              app.kubernetes.io/component: server
          matchLabelKeys: [pod-template-hash]
        - maxSkew: 1
          topologyKey: topology.kubernetes.io/zone
          whenUnsatisfiable: ScheduleAnyway
          labelSelector:
            matchLabels:
              app.kubernetes.io/name: atelier
              app.kubernetes.io/component: server
          matchLabelKeys: [pod-template-hash]
      affinity:
        podAntiAffinity:
          preferredDuringSchedulingIgnoredDuringExecution:
            - weight: 100
              podAffinityTerm:
                topologyKey: kubernetes.io/hostname
                labelSelector:
                  matchLabels:
                    app.kubernetes.io/name: atelier
                    app.kubernetes.io/component: server
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
        seccompProfile:
          type: RuntimeDefault
      containers:
        - name: atelier
          image: atelier  # docker/Dockerfile; the overlays pin it by digest (images:)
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
            # Idle connections from the balancer outlive HAProxy's pool of them (it closes half
            # every pool-purge-delay, 5 s): with the default 5 s both close at once, and a
            # request sent on a connection the server has just closed fails there (the fleet
            # test saw GETs retried on another instance, off their model's; a POST is not
            # retried).
            - name: ATELIER_KEEP_ALIVE
              value: "60"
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
            # The balancer's X-Forwarded-For names the client (logs, per-client fairness),
            # believed from the private ranges, where the pods are: the network policy lets in
            # only the balancer and the scraper. Narrow it to your cluster's pod CIDR.
            - name: ATELIER_TRUSTED_PROXIES
              value: "10.0.0.0/8,172.16.0.0/12,192.168.0.0/16,fd00::/8"
            - name: XDG_CACHE_HOME  # Mesa's shader cache, on the writable /tmp
              value: /tmp/cache
          # Warm-up (each worker renders every style) before any traffic: up to 60 s.
          startupProbe:
            httpGet: {path: /api/v1/health/ready, port: http}
            periodSeconds: 2
            failureThreshold: 30
          # Readiness fails only for warming_up, draining (Kubernetes has already taken a
          # terminating pod out of the endpoints), shutting_down, warmup_failed, no_gpu; a full
          # queue is a 429 to the request, never unready. 3 failures 5 s apart, each allowed
          # 3 s: a burst that slows the answers of every pod at once cannot empty the fleet.
          readinessProbe:
            httpGet: {path: /api/v1/health/ready, port: http}
            periodSeconds: 5
            timeoutSeconds: 3
            failureThreshold: 3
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
              ephemeral-storage: 1Gi
            limits:
              # The server's bound with default flags is 2 GB (docs/RELIABILITY.md).
              memory: 2560Mi
              # /tmp (its 1Gi: Mesa's shader cache) and the container's log.
              ephemeral-storage: 2Gi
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
