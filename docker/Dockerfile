# flock swarm image, compiled inside Docker: Debian 12 (bookworm) with Fast DDS 2.9 from Debian's
# archive. For engines that have debian:bookworm (or can pull it), or any base of the same Debian
# whose containers reach the package archive during the build (`scripts/docker-base.sh build` makes
# flock-base:bookworm with debootstrap when there is no registry). From the repository root:
#   docker build -f docker/Dockerfile -t flock:latest .
#   docker build -f docker/Dockerfile --build-arg BASE=flock-base:bookworm -t flock:latest .
# Without a registry, scripts/docker-image.sh builds the same image faster, from the host's build
# (docker/Dockerfile.host; docs/docker.md). The build stage compiles and installs the processes
# (tests and benchmarks off); the runtime stage holds the five processes of a simulated swarm,
# their data (presets, scenarios, DDS profiles, the plot script), the entry script, and Debian's
# runtime libraries.
ARG BASE=debian:bookworm

FROM ${BASE} AS build
RUN apt-get update \
 && apt-get install -y --no-install-recommends \
      build-essential cmake git ca-certificates \
      libeigen3-dev libspdlog-dev libfmt-dev libcli11-dev nlohmann-json3-dev \
      libfastrtps-dev libfastcdr-dev fastddsgen \
 && rm -rf /var/lib/apt/lists/*
WORKDIR /src
COPY . .
# Portable (no -march=native): the image runs on any x86-64 CPU, and the MRF step is also compiled
# for x86-64-v3 and x86-64-v4 and chosen at run time (docs/performance.md, "Portable builds").
RUN cmake -S . -B /build -DCMAKE_BUILD_TYPE=Release -DFLOCK_NATIVE=OFF \
      -DFLOCK_BUILD_TESTS=OFF -DFLOCK_BUILD_BENCH=OFF -DFLOCK_WITH_DDS=ON \
 && cmake --build /build -j"$(nproc)" \
 && cmake --install /build --prefix /opt/flock --strip \
 && cd /opt/flock/bin && rm -rf flock-experiment flock-mocap-bridge flock-tello-bridge flock-view ../share/flock/view \
 && install -m 755 /src/docker/entry.sh /opt/flock/bin/flock-docker-entry

FROM ${BASE} AS runtime
# The same packages as scripts/docker-base.sh runtime: python3-munkres, libblas3 and liblapack3
# keep apt from taking scipy (with pythran, gcc and the boost headers) and OpenBLAS; what no process
# loads is purged (1.41 GB without both steps).
RUN apt-get update \
 && apt-get install -y --no-install-recommends \
      libfastrtps2.9 libfastcdr1 libspdlog1.10 libfmt9 fastdds-tools python3-matplotlib \
      python3-munkres libblas3 liblapack3 \
 && dpkg --purge --force-depends python3-sympy python3-mpmath unicode-data python3-pil.imagetk python3-tk \
      tk8.6-blt2.5 blt libtk8.6 libtcl8.6 python3-lxml libxslt1.1 libxml2 libicu72 \
 && rm -rf /var/lib/apt/lists/* /var/cache/apt/*.bin /usr/share/doc/* /usr/share/man/* /usr/share/locale/* \
 && useradd --system --uid 990 --user-group --create-home --home-dir /home/flock flock
# The install step's layout: /opt/flock/bin and /opt/flock/share/flock/{presets,scenarios,dds,scripts};
# the binaries find their data relative to themselves.
COPY --from=build /opt/flock/ /opt/flock/
ENV PATH=/opt/flock/bin:$PATH MPLCONFIGDIR=/tmp/matplotlib
# Unprivileged by default; SIGTERM (docker stop) shuts every node down cleanly.
USER flock
WORKDIR /home/flock
CMD ["flock-swarm", "--help"]
