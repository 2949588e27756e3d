# Scrape configuration for the Prometheus Operator (monitoring.coreos.com/v1 PodMonitors), for
# clusters that run it; the pods' prometheus.io/* annotations serve annotation-based scrape
# configs. Use one of the two, not both (each pod would be scraped twice). Without the
# Operator's CRDs `kubectl apply` refuses a PodMonitor: remove this component from the overlay.
apiVersion: kustomize.config.k8s.io/v1alpha1
kind: Component
resources:
  - podmonitor.yaml
