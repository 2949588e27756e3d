# HAProxy in front of the server pods, with deploy/haproxy/haproxy.cfg (its ConfigMap comes
# from deploy/haproxy/kustomization.yaml: the file the fleet test runs). It finds the pods in
# the headless Service's DNS records, hashes renders by ?model= and checks each pod's
# readiness itself. docs/DEPLOY.md says why HAProxy.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: atelier-balancer
spec:
  # Two, on two nodes. Each keeps its own ring: with HAProxy 2.6 a ring is keyed by slot, and
  # two balancers fill their slots in the order DNS answered, so after pod churn they may
  # place a model on different pods (docs/DEPLOY.md, "Two balancers").
  replicas: 2
  strategy:
    rollingUpdate:
      maxUnavailable: 0
      maxSurge: 1
  selector:
    matchLabels:
      app.kubernetes.io/name: atelier
      app.kubernetes.io/component: balancer
  template:
    metadata:
      labels:
        app.kubernetes.io/component: balancer
      annotations:
        prometheus.io/scrape: "true"
        prometheus.io/port: "8404"
        prometheus.io/path: /metrics
    spec:
      # preStop: 5 s, then up to hard-stop-after (70 s) for the requests in flight.
      terminationGracePeriodSeconds: 80
      automountServiceAccountToken: false
      enableServiceLinks: false
      securityContext:
        runAsNonRoot: true
        runAsUser: 99  # the haproxy user of the haproxy image
        runAsGroup: 99
        seccompProfile:
          type: RuntimeDefault
      topologySpreadConstraints:
        - maxSkew: 1
          topologyKey: topology.kubernetes.io/zone
          whenUnsatisfiable: ScheduleAnyway
          labelSelector:
            matchLabels:
              app.kubernetes.io/name: atelier
              app.kubernetes.io/component: balancer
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
                    app.kubernetes.io/component: balancer
      containers:
        - name: haproxy
          image: haproxy  # the haproxy:2.6 image; the overlays pin it by digest (images:)
          command: ["haproxy", "-db", "-f", "/usr/local/etc/haproxy/haproxy.cfg"]
          ports:
            - name: http
              containerPort: 8080
            - name: stats
              containerPort: 8404
          env:
            - name: POD_NAMESPACE
              valueFrom:
                fieldRef:
                  fieldPath: metadata.namespace
            - name: ATELIER_LB_BIND
              value: ":8080"
            - name: ATELIER_LB_STATS
              value: ":8404"
            # Fully qualified (HAProxy applies no search domains); change cluster.local where
            # the cluster has another domain.
            - name: ATELIER_LB_SERVICE
              value: atelier-headless.$(POD_NAMESPACE).svc.cluster.local
          readinessProbe:
            httpGet: {path: /healthz, port: http}
            periodSeconds: 5
            timeoutSeconds: 3
            failureThreshold: 3
          livenessProbe:
            httpGet: {path: /healthz, port: http}
            periodSeconds: 10
            timeoutSeconds: 3
            failureThreshold: 3
          lifecycle:
            preStop:
              # SIGTERM is HAProxy's hard stop, which would cut the renders in flight. First
              # serve on while the endpoint's removal spreads, then SIGUSR1 (soft stop: stop
              # accepting, finish what is in flight) and wait for it to exit.
              exec:
                command: ["/bin/sh", "-c", "sleep 5; kill -USR1 1; while kill -0 1 2>/dev/null; do sleep 1; done"]
          resources:
            requests:
              cpu: 250m
              memory: 128Mi
              ephemeral-storage: 64Mi
            limits:
              memory: 512Mi
              ephemeral-storage: 256Mi  # its request log, until kubelet rotates it
          securityContext:
            readOnlyRootFilesystem: true
            allowPrivilegeEscalation: false
            capabilities:
              drop: ["ALL"]
          volumeMounts:
            - name: config
              mountPath: /usr/local/etc/haproxy
              readOnly: true
      volumes:
        - name: config
          configMap:
            name: atelier-balancer  # generated with a hash suffix: a new config rolls the pods
---
# What clients (an Ingress, or a LoadBalancer in an overlay) connect to.
apiVersion: v1
kind: Service
metadata:
  name: atelier
spec:
  selector:
    app.kubernetes.io/name: atelier
    app.kubernetes.io/component: balancer
  ports:
    - name: http
      port: 80
      targetPort: http
---
apiVersion: policy/v1
kind: PodDisruptionBudget
metadata:
  name: atelier-balancer
spec:
  maxUnavailable: 1
  selector:
    matchLabels:
      app.kubernetes.io/name: atelier
      app.kubernetes.io/component: balancer
