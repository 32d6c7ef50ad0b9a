# evo on Debian 12: one image for the coordinator, workers and monitors.
#   docker build -f deploy/Dockerfile -t evo .        (from the repository root)
#   docker run --rm --network host evo run            (the embedded default job, local workers)
# The image builds with the same script as a bare machine (scripts/setup.sh) and runs the
# built binary; deploy/compose.yaml and deploy/kubernetes/ use it.
FROM debian:12

ENV DEBIAN_FRONTEND=noninteractive
WORKDIR /opt/evo
COPY . /opt/evo
RUN bash scripts/setup.sh \
 && ln -s /opt/evo/build/cli/evo /usr/local/bin/evo \
 && mkdir -p /etc/evo /jobs /runs \
 && cp deploy/cyclonedds-cluster.xml deploy/cyclonedds-loopback.xml /etc/evo/ \
 && cp examples/*.textproto /jobs/ \
 && rm -rf /var/lib/apt/lists/*

# Unicast discovery (deploy/cyclonedds-cluster.xml); set EVO_PEERS to the coordinator's host.
ENV CYCLONEDDS_URI=file:///etc/evo/cyclonedds-cluster.xml \
    EVO_DDS_INTERFACE=eth0 \
    EVO_LOG_LEVEL=info
# DDS domain 0: discovery 7410 + 2i, data 7411 + 2i for participant index i.
EXPOSE 7400-7500/udp
VOLUME ["/runs"]
WORKDIR /runs
ENTRYPOINT ["evo"]
CMD ["help"]
