# One coordinator, N workers and a monitor on one Docker host:
#   docker compose -f deploy/compose.yaml up --build --scale worker=4
#   EVO_JOBS=/srv/evo/jobs EVO_JOB=myjob.textproto docker compose -f deploy/compose.yaml up -d
# The job is EVO_JOB, a file in the host folder EVO_JOBS (default: the repository's examples/quickstart/;
# a relative path is relative to deploy/), bind-mounted read-only at /jobs. Results go to the
# named volume "runs", one folder per job name: the coordinator's default run folder,
# /var/lib/evo/runs/<job name>. Discovery is a star: every service lists the coordinator as
# its DDS peer and the coordinator answers whoever it hears from, so scaled workers need no
# list of their own. Workers serve the job and exit when it is done.
#
# Restarts: `restart: on-failure` restarts an exit 1 (the coordinator resumes from its
# checkpoint, --restartable); Docker cannot exempt an exit code, so EVO_ON_BAD_INPUT=hold makes
# the image's entrypoint hold a container whose evo exited 2 (bad input, e.g. a job file that
# no longer matches the run in its folder) instead of exiting: it stays up, idle and
# unhealthy, with the reason in its log, until it is fixed and restarted (deploy/README.md).
name: evo

x-evo: &evo
  build:
    context: ..
    dockerfile: deploy/Dockerfile
  image: evo:latest
  init: true               # an init process as PID 1 reaps evaluator and worker children
  environment: &evo-env
    CYCLONEDDS_URI: file:///etc/evo/cyclonedds-cluster.xml
    EVO_PEERS: coordinator,monitor
    EVO_DDS_INTERFACE: eth0
    EVO_DDS_LEASE: 5 s
    EVO_ON_BAD_INPUT: hold
  networks: [evo]

services:
  coordinator:
    <<: *evo
    command: ["coordinator", "/jobs/${EVO_JOB:-rastrigin_ring.textproto}", "--restartable"]
    volumes:
      - {type: bind, source: "${EVO_JOBS:-../examples/quickstart}", target: /jobs, read_only: true}
      - {type: volume, source: runs, target: /var/lib/evo/runs}
    restart: on-failure
    stop_grace_period: 60s   # SIGTERM: the coordinator checkpoints, then exits

  worker:
    <<: *evo
    command: ["worker", "--exit-when-done", "--lost-grace", "300"]
    depends_on: [coordinator]
    restart: on-failure
    stop_grace_period: 30s   # SIGTERM hands unstarted tasks back at once
    deploy:
      replicas: 2

  monitor:
    <<: *evo
    command: ["monitor", "--until-done"]
    depends_on: [coordinator]
    tty: true

volumes:
  runs: {}

networks:
  evo: {}
