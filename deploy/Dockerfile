# evo on Debian 12: one image for the coordinator, workers and monitors.
#   docker build -f deploy/Dockerfile -t evo --build-arg EVO_COMMIT=$(git rev-parse --short=12 HEAD) .
#                                                     (from the repository root; see .dockerignore)
#   docker run --rm --network host evo run            (the embedded default job, local workers)
#   docker run --rm --network host -v "$PWD/examples/quickstart:/jobs:ro" evo run /jobs/rastrigin_ring.textproto
# Two stages. `build` installs the Debian 12 packages of scripts/setup.sh that building evo
# needs, builds the evo target and installs the build's runtime component (cmake/install.cmake:
# bin/evo, its shared libraries, share/evo). The image is Debian 12 with only the shared
# libraries evo links, that component, the DDS configurations in /etc/evo and the entrypoint
# deploy/evo-entrypoint.sh; it runs as user evo (uid 10001). Job files are not in the image:
# mount them (deploy/compose.yaml and deploy/kubernetes/ mount them at /jobs).

FROM debian:12 AS build
ARG DEBIAN_FRONTEND=noninteractive
RUN apt-get update -q \
 && apt-get install -y -q --no-install-recommends \
      build-essential cmake pkg-config cyclonedds-dev cyclonedds-tools libprotobuf-dev \
      protobuf-compiler libode-dev libeigen3-dev libspdlog-dev nlohmann-json3-dev \
      libgtest-dev libgmock-dev \
 && rm -rf /var/lib/apt/lists/*
WORKDIR /src
COPY . .
# .git is not in the build context: `evo --version` names the commit given here.
ARG EVO_COMMIT=unknown
# Configuring needs GoogleTest (tests/), but only evo and its libraries are built.
RUN cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo -DEVO_GIT_COMMIT="$EVO_COMMIT" \
 && cmake --build build -j"$(nproc)" --target evo \
 && cmake --install build --prefix /opt/evo --component runtime --strip

FROM debian:12
ARG DEBIAN_FRONTEND=noninteractive
# More packages for the image, e.g. the interpreter of an external problem's evaluators:
#   docker build --build-arg EVO_RUNTIME_EXTRA="python3 python3-numpy" ...
ARG EVO_RUNTIME_EXTRA=""
# The packages of the shared libraries evo and libevo_*.so link (their own dependencies come
# with them: libccd2, libssl3, libiceoryx-*, zlib1g, libacl1). libddsc0debian also holds the
# DDS Security plugins that --security loads.
RUN apt-get update -q \
 && apt-get install -y -q --no-install-recommends \
      libc6 libgcc-s1 libstdc++6 libfmt9 libspdlog1.10 libprotobuf32 libddsc0debian libode8 \
      ${EVO_RUNTIME_EXTRA} \
 && rm -rf /var/lib/apt/lists/* \
 && useradd --uid 10001 --user-group --no-create-home --home-dir /var/lib/evo \
            --shell /usr/sbin/nologin evo \
 && install -d -o evo -g evo /var/lib/evo /var/lib/evo/runs \
 && install -d /etc/evo /jobs
COPY --from=build /opt/evo/ /usr/local/
COPY deploy/cyclonedds-cluster.xml deploy/cyclonedds-loopback.xml /etc/evo/
COPY deploy/evo-entrypoint.sh /usr/local/bin/evo-entrypoint

# Unicast discovery (deploy/cyclonedds-cluster.xml); set EVO_PEERS to the coordinator's host.
ENV CYCLONEDDS_URI=file:///etc/evo/cyclonedds-cluster.xml \
    EVO_DDS_INTERFACE=eth0 \
    EVO_LOG_LEVEL=info
# DDS domain 0: discovery 7410 + 2i, data 7411 + 2i for participant index i.
EXPOSE 7400-7500/udp
USER 10001:10001
# The coordinator's default run folder is runs/<job name> under the working directory:
# /var/lib/evo/runs/<job name>, on the volume.
WORKDIR /var/lib/evo
VOLUME ["/var/lib/evo/runs"]
# Unhealthy while evo-entrypoint holds a container whose evo exited 2 (EVO_ON_BAD_INPUT=hold).
HEALTHCHECK --interval=30s --timeout=5s CMD test ! -e "${EVO_HELD_FILE:-/tmp/evo-held}"
ENTRYPOINT ["evo-entrypoint"]
CMD ["help"]
