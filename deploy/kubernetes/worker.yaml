# Workers: a Deployment to scale up and down while the job runs (workers may join and leave
# at any time; a pod that is killed has its leased tasks re-issued). One evaluating process
# per pod: request one CPU each and scale the replicas to the cores you have.
#   kubectl scale deployment/evo-worker --replicas=200
apiVersion: apps/v1
kind: Deployment
metadata:
  name: evo-worker
  labels: {app.kubernetes.io/name: evo, app.kubernetes.io/component: worker}
spec:
  replicas: 4
  selector:
    matchLabels: {app.kubernetes.io/name: evo, app.kubernetes.io/component: worker}
  template:
    metadata:
      labels: {app.kubernetes.io/name: evo, app.kubernetes.io/component: worker}
    spec:
      securityContext: {runAsNonRoot: true, runAsUser: 10001, runAsGroup: 10001}
      terminationGracePeriodSeconds: 30   # SIGTERM hands unstarted tasks back at once
      containers:
        - name: worker
          image: evo:latest
          imagePullPolicy: IfNotPresent
          args: ["worker", "--lost-grace", "600"]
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
            requests: {cpu: "1", memory: 256Mi}
            limits: {memory: 1Gi}
          volumeMounts:
            - {name: dds, mountPath: /etc/evo-dds}
      volumes:
        - name: dds
          configMap: {name: evo-dds}
