apiVersion: apps/v1
kind: Deployment
metadata:
  name: atelier
spec:
  template:
    spec:
      runtimeClassName: nvidia
      nodeSelector:
        nvidia.com/gpu.present: "true"
      tolerations:
        - key: nvidia.com/gpu
          operator: Exists
          effect: NoSchedule
      containers:
        - name: atelier
          env:
            - name: ATELIER_WORKERS
              value: "4"
            - name: ATELIER_EGL_DEVICE
              value: "0"
            # A pod that got no usable GPU fails at start-up (exit 4, naming the CPU
            # rasteriser) instead of serving slowly on llvmpipe.
            - name: ATELIER_REQUIRE_GPU
              value: "true"
            # The driver's EGL/GL libraries are mounted only with the graphics capability.
            - name: NVIDIA_DRIVER_CAPABILITIES
              value: graphics,utility
          resources:
            requests:
              cpu: "4"
              memory: 2Gi
            limits:
              nvidia.com/gpu: 1
              memory: 4Gi
