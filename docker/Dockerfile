# flock swarm image: Debian 12 (bookworm) with Fast DDS 2.9 from Debian's archive.
# Build from the repository root:   docker build -f docker/Dockerfile -t flock:latest .
# The build stage compiles and installs the processes (tests and benchmarks off); the runtime stage
# holds only the installed tree (binaries, presets, scenarios, DDS profiles, the plot script), plus
# Debian's runtime libraries.

FROM debian:bookworm AS build
RUN apt-get update \
 && apt-get install -y --no-install-recommends \
      build-essential cmake git ca-certificates \
      libeigen3-dev libspdlog-dev libfmt-dev libcli11-dev \
      libfastrtps-dev libfastcdr-dev fastddsgen \
 && rm -rf /var/lib/apt/lists/*
WORKDIR /src
COPY . .
RUN cmake -S . -B /build -DCMAKE_BUILD_TYPE=Release \
      -DFLOCK_BUILD_TESTS=OFF -DFLOCK_BUILD_BENCH=OFF -DFLOCK_WITH_DDS=ON \
 && cmake --build /build -j"$(nproc)" \
 && cmake --install /build --prefix /opt/flock

FROM debian:bookworm AS runtime
RUN apt-get update \
 && apt-get install -y --no-install-recommends \
      libfastrtps2.9 libfastcdr1 libspdlog1.10 libfmt9 fastdds-tools \
      python3 python3-matplotlib iproute2 \
 && rm -rf /var/lib/apt/lists/*
# The install step's layout: /opt/flock/bin and /opt/flock/share/flock/{presets,scenarios,dds,scripts};
# the binaries find their data relative to themselves.
COPY --from=build /opt/flock/ /opt/flock/
ENV PATH=/opt/flock/bin:$PATH
# Unprivileged by default; SIGTERM (docker stop) shuts every node down cleanly.
RUN useradd --system --create-home flock
USER flock
WORKDIR /home/flock
CMD ["flock-swarm", "--help"]
