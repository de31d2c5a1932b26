# flock swarm image: Debian 12 (bookworm) with Fast DDS 2.9 from Debian's archive.
# Build from the repository root:   docker build -f docker/Dockerfile -t flock:latest .
# The build stage compiles the processes (tests and benchmarks off); the runtime stage holds only
# the binaries, the presets and the Fast DDS XML profiles, plus Debian's runtime libraries.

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
 && cmake --build /build -j"$(nproc)" --target flock-sim flock-agent flock-leader flock-ctl flock-swarm

FROM debian:bookworm AS runtime
RUN apt-get update \
 && apt-get install -y --no-install-recommends \
      libfastrtps2.9 libfastcdr1 libspdlog1.10 libfmt9 fastdds-tools \
      python3 python3-matplotlib iproute2 \
 && rm -rf /var/lib/apt/lists/*
COPY --from=build /build/bin/ /opt/flock/bin/
COPY config/ /opt/flock/config/
COPY scripts/ /opt/flock/scripts/
ENV PATH=/opt/flock/bin:$PATH \
    FLOCK_PRESET_DIR=/opt/flock/config/presets \
    FLOCK_DDS_PROFILES=/opt/flock/config/dds/flock_profiles.xml \
    FLOCK_SCRIPT_DIR=/opt/flock/scripts
# Unprivileged by default; SIGTERM (docker stop) shuts every node down cleanly.
RUN useradd --system --create-home flock
USER flock
WORKDIR /home/flock
CMD ["flock-swarm", "--help"]
