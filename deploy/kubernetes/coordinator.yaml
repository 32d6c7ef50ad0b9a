# The coordinator of one job: a Kubernetes Job (it ends when the evolution ends) with its run
# folder on a PersistentVolumeClaim. If the node dies or the pod is killed, Kubernetes starts
# the same command again and --restartable resumes from the last checkpoint on the volume;
# workers ride out the gap (--lost-grace). A headless Service gives the pod a stable DNS
# name for DDS discovery (evo-coordinator).
#   kubectl apply -f deploy/kubernetes/            (then scale: kubectl scale deploy/evo-worker --replicas=50)
#   kubectl logs -f job/evo-coordinator
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: evo-runs
  labels: {app.kubernetes.io/name: evo}
spec:
  accessModes: [ReadWriteOnce]
  resources:
    requests:
      storage: 10Gi
---
apiVersion: v1
kind: Service
metadata:
  name: evo-coordinator
  labels: {app.kubernetes.io/name: evo}
spec:
  clusterIP: None          # headless: the name resolves to the pod's own address
  publishNotReadyAddresses: true
  selector:
    app.kubernetes.io/name: evo
    app.kubernetes.io/component: coordinator
  ports:
    - {name: dds, port: 7410, protocol: UDP}
---
apiVersion: batch/v1
kind: Job
metadata:
  name: evo-coordinator
  labels: {app.kubernetes.io/name: evo, app.kubernetes.io/component: coordinator}
spec:
  backoffLimit: 20         # restarts (each resumes from the checkpoint)
  template:
    metadata:
      labels: {app.kubernetes.io/name: evo, app.kubernetes.io/component: coordinator}
    spec:
      restartPolicy: OnFailure
      containers:
        - name: coordinator
          image: evo:latest
          imagePullPolicy: IfNotPresent
          args: ["coordinator", "/jobs/rastrigin_ring.textproto", "--run-dir", "/runs/current",
                 "--restartable"]
          env:
            - {name: CYCLONEDDS_URI, value: "file:///etc/evo-dds/cyclonedds.xml"}
            - {name: EVO_PEERS, value: "evo-coordinator"}
            - {name: EVO_DDS_INTERFACE, value: "eth0"}
          resources:
            requests: {cpu: "1", memory: 512Mi}
          volumeMounts:
            - {name: runs, mountPath: /runs}
            - {name: dds, mountPath: /etc/evo-dds}
      volumes:
        - name: runs
          persistentVolumeClaim: {claimName: evo-runs}
        - name: dds
          configMap: {name: evo-dds}
