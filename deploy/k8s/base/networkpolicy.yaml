# The server pods take connections from the balancer and from the metrics scraper only, on
# their one port, and open none (they need no DNS: the models and data are volumes). The
# scraper is Prometheus in the namespace `monitoring`: change both selectors to yours.
# kubelet's probes come from the node and are not subject to these rules on common CNIs.
apiVersion: networking.k8s.io/v1
kind: NetworkPolicy
metadata:
  name: atelier-server
spec:
  podSelector:
    matchLabels:
      app.kubernetes.io/name: atelier
      app.kubernetes.io/component: server
  policyTypes: [Ingress, Egress]
  ingress:
    - from:
        - podSelector:
            matchLabels:
              app.kubernetes.io/name: atelier
              app.kubernetes.io/component: balancer
        - namespaceSelector:
            matchLabels:
              kubernetes.io/metadata.name: monitoring
          podSelector:
            matchLabels:
              app.kubernetes.io/name: prometheus
      ports:
        - port: http
          protocol: TCP
  egress: []
---
# The balancer: its HTTP port from anywhere (the ingress controller or a load balancer), its
# stats port from the scraper; out, only the server pods and the cluster DNS (kube-dns, in
# kube-system, which CoreDNS keeps as its label). With NodeLocal DNSCache the pods ask a
# link-local address instead (169.254.20.10 by default): add it as an ipBlock.
apiVersion: networking.k8s.io/v1
kind: NetworkPolicy
metadata:
  name: atelier-balancer
spec:
  podSelector:
    matchLabels:
      app.kubernetes.io/name: atelier
      app.kubernetes.io/component: balancer
  policyTypes: [Ingress, Egress]
  ingress:
    - ports:
        - port: http
          protocol: TCP
    - from:
        - namespaceSelector:
            matchLabels:
              kubernetes.io/metadata.name: monitoring
          podSelector:
            matchLabels:
              app.kubernetes.io/name: prometheus
      ports:
        - port: stats
          protocol: TCP
  egress:
    - to:
        - podSelector:
            matchLabels:
              app.kubernetes.io/name: atelier
              app.kubernetes.io/component: server
      ports:
        - port: 8080
          protocol: TCP
    - to:
        - namespaceSelector:
            matchLabels:
              kubernetes.io/metadata.name: kube-system
          podSelector:
            matchLabels:
              k8s-app: kube-dns
      ports:
        - port: 53
          protocol: UDP
        - port: 53
          protocol: TCP
