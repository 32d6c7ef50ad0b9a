# A monitor that logs the job's progress as JSON lines (kubectl logs -f deploy/evo-monitor).
# For the full-screen view run `kubectl run -it --rm evo-top --image=evo:latest -- monitor`
# with the same environment.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: evo-monitor
  labels: {app.kubernetes.io/name: evo, app.kubernetes.io/component: monitor}
spec:
  replicas: 1
  selector:
    matchLabels: {app.kubernetes.io/name: evo, app.kubernetes.io/component: monitor}
  template:
    metadata:
      labels: {app.kubernetes.io/name: evo, app.kubernetes.io/component: monitor}
    spec:
      securityContext: {runAsNonRoot: true, runAsUser: 10001, runAsGroup: 10001}
      containers:
        - name: monitor
          image: evo:latest
          imagePullPolicy: IfNotPresent
          args: ["monitor", "--jsonl"]
          env:
            - {name: CYCLONEDDS_URI, value: "file:///etc/evo-dds/cyclonedds.xml"}
            - {name: EVO_PEERS, value: "evo-coordinator"}
            - {name: EVO_DDS_INTERFACE, value: "eth0"}
            # A Deployment restarts every exit: on exit 2 (bad input) the entrypoint holds the
            # container instead, not ready, with the reason in its log (deploy/README.md).
            - {name: EVO_ON_BAD_INPUT, value: "hold"}
          readinessProbe:
            exec: {command: ["/bin/sh", "-c", "test ! -e /tmp/evo-held"]}
            periodSeconds: 10
          resources:
            requests: {cpu: 100m, memory: 128Mi}
          volumeMounts:
            - {name: dds, mountPath: /etc/evo-dds}
      volumes:
        - name: dds
          configMap: {name: evo-dds}
