# One coordinator, N workers and a monitor on one Docker host (or a swarm):
#   docker compose -f deploy/compose.yaml up --build --scale worker=4
# The job is EVO_JOB (a file in /jobs: the image's examples, or mount your own); results go to
# the named volume "runs" (/runs/<job name>). Discovery is a star: every service lists the
# coordinator as its DDS peer and the coordinator answers whoever it hears from, so scaled
# workers need no list of their own. Workers serve the job and exit when it is done.
name: evo

x-evo: &evo
  build:
    context: ..
    dockerfile: deploy/Dockerfile
  image: evo:latest
  environment: &evo-env
    CYCLONEDDS_URI: file:///etc/evo/cyclonedds-cluster.xml
    EVO_PEERS: coordinator,monitor
    EVO_DDS_INTERFACE: eth0
    EVO_DDS_LEASE: 5 s
  networks: [evo]

services:
  coordinator:
    <<: *evo
    command: ["coordinator", "/jobs/${EVO_JOB:-rastrigin_ring.textproto}",
              "--run-dir", "/runs/current", "--restartable"]
    volumes:
      - runs:/runs
    restart: on-failure

  worker:
    <<: *evo
    command: ["worker", "--exit-when-done", "--lost-grace", "300"]
    depends_on: [coordinator]
    restart: on-failure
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
