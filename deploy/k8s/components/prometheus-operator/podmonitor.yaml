# The server pods' /metrics (atelier_queue_depth for the HPA through the Prometheus adapter,
# averaged over 1 m: a 15 s interval gives it four samples). The Prometheus resource must
# select these (its podMonitorSelector, e.g. a `release` label with kube-prometheus-stack).
apiVersion: monitoring.coreos.com/v1
kind: PodMonitor
metadata:
  name: atelier
  labels:
    app.kubernetes.io/name: atelier
spec:
  selector:
    matchLabels:
      app.kubernetes.io/name: atelier
      app.kubernetes.io/component: server
  podMetricsEndpoints:
    - port: http
      path: /metrics
      interval: 15s
---
# The balancer's Prometheus exporter (HAProxy's own: per-slot state, retries, queue).
apiVersion: monitoring.coreos.com/v1
kind: PodMonitor
metadata:
  name: atelier-balancer
  labels:
    app.kubernetes.io/name: atelier
spec:
  selector:
    matchLabels:
      app.kubernetes.io/name: atelier
      app.kubernetes.io/component: balancer
  podMetricsEndpoints:
    - port: stats
      path: /metrics
      interval: 15s
