# Scales on the render queue per pod (atelier_queue_depth from /metrics, served to the HPA by
# the Prometheus adapter with deploy/k8s/prometheus-adapter/rules.yaml), with CPU as the
# fallback when the custom metric is missing.
apiVersion: autoscaling/v2
kind: HorizontalPodAutoscaler
metadata:
  name: atelier
spec:
  scaleTargetRef:
    apiVersion: apps/v1
    kind: Deployment
    name: atelier
  minReplicas: 3
  maxReplicas: 20
  metrics:
    - type: Pods
      pods:
        metric:
          name: atelier_queue_depth
        target:
          type: AverageValue
          averageValue: "4"  # jobs waiting per pod: 2 workers busy and 4 queued is enough
    - type: Resource
      resource:
        name: cpu
        target:
          type: Utilization
          averageUtilization: 75
  behavior:
    scaleDown:
      stabilizationWindowSeconds: 300  # a new pod's model cache is cold: keep pods a while
