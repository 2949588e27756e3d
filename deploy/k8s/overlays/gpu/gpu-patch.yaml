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
            # Frame memory for 4 workers: the CPU base's 768 MiB is 2 x 384; on a GPU the
            # targets live in video memory, the images being encoded in RAM.
            - name: ATELIER_RENDER_MEMORY_MB
              value: "1536"
            - name: ATELIER_EGL_DEVICE
              value: "0"
            # A pod that got no usable GPU fails at start-up (exit 4, naming the CPU
            # rasteriser) instead of serving slowly on llvmpipe.
            - name: ATELIER_REQUIRE_GPU
              value: "true"
            # The driver's EGL/GL libraries are mounted only with the graphics capability.
            - name: NVIDIA_DRIVER_CAPABILITIES
              value: graphics,utility
          # The limit is the documented bound (docs/RELIABILITY.md, "Memory under abuse") with
          # these flags, the importers included, since the pod's cgroup counts them: code and
          # contexts 260 MiB + model cache 256 and scene copies 256 + response and turntable
          # caches 192 + frame memory 1536 + request bodies 256 + responses being written 256
          # = 3,012 MiB for the server, plus 2 importers x 4 GiB of address space each
          # (--import-workers 2, RLIMIT_AS) = 11,204 MiB: 11Gi. The request is what it uses in
          # steady state (the server's caches full, importers idle).
          resources:
            requests:
              cpu: "4"
              memory: 3Gi
            limits:
              nvidia.com/gpu: 1
              memory: 11Gi
