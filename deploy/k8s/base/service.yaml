# The server pods by name for the balancer, not a virtual IP: a headless Service, whose DNS
# answers list every ready pod (SRV _http._tcp.atelier-headless.NAMESPACE.svc.cluster.local,
# with the port, and A records). HAProxy's server-template fills its slots from them
# (deploy/haproxy/haproxy.cfg). Clients use the Service `atelier` (balancer.yaml).
apiVersion: v1
kind: Service
metadata:
  name: atelier-headless
spec:
  clusterIP: None
  # Only ready pods: a warming or terminating pod is not listed (the default, said here
  # because the balancer relies on it).
  publishNotReadyAddresses: false
  selector:
    app.kubernetes.io/name: atelier
    app.kubernetes.io/component: server
  ports:
    - name: http  # the SRV record's _http._tcp: the name HAProxy asks for
      port: 8080
      targetPort: http
      protocol: TCP
