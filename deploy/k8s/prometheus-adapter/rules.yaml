# prometheus-adapter's rule (its `rules:` setting, e.g. the Helm chart's values `rules.custom`)
# that serves atelier_queue_depth per pod to the custom metrics API, for base/hpa.yaml.
# Prometheus scrapes the pods by their prometheus.io/* annotations (base/deployment.yaml).
rules:
  - seriesQuery: 'atelier_queue_depth{namespace!="",pod!=""}'
    resources:
      overrides:
        namespace: {resource: namespace}
        pod: {resource: pod}
    name:
      matches: "^atelier_queue_depth$"
      as: "atelier_queue_depth"
    # Averaged over a minute: one burst must not add pods whose caches start cold.
    metricsQuery: 'avg_over_time(atelier_queue_depth{<<.LabelMatchers>>}[1m])'
