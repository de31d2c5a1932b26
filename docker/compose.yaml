# A simulated swarm, one container per process, on one Docker network (UDP, multicast discovery).
# From the repository root:   docker compose -f docker/compose.yaml up --build
# Containers do not share /dev/shm, so the profile is UDP-only ("udp_only"); every process uses
# the same domain and swarm name (partition). Stop with Ctrl-C or `docker compose down`.
x-flock: &flock
  image: flock:latest
  build:
    context: ..
    dockerfile: docker/Dockerfile
  networks: [swarm]
  stop_signal: SIGTERM
  stop_grace_period: 5s
  restart: "no"

services:
  sim:
    <<: *flock
    command: ["sh", "-c", "exec flock-sim --vehicles 7 --seed 1 --domain 7 --swarm compose --dds-profile udp_only --preset paper-tuned"]

  leader:
    <<: *flock
    depends_on: [sim]
    command: ["sh", "-c", "exec flock-leader --domain 7 --swarm compose --dds-profile udp_only --preset paper-tuned"]

  # Followers 2..7, one container each (ids must be unique: a duplicate refuses to start).
  agent-2: &agent
    <<: *flock
    depends_on: [sim, leader]
    command: ["sh", "-c", "exec flock-agent --id 2 --domain 7 --swarm compose --dds-profile udp_only --preset paper-tuned"]
  agent-3:
    <<: *agent
    command: ["sh", "-c", "exec flock-agent --id 3 --domain 7 --swarm compose --dds-profile udp_only --preset paper-tuned"]
  agent-4:
    <<: *agent
    command: ["sh", "-c", "exec flock-agent --id 4 --domain 7 --swarm compose --dds-profile udp_only --preset paper-tuned"]
  agent-5:
    <<: *agent
    command: ["sh", "-c", "exec flock-agent --id 5 --domain 7 --swarm compose --dds-profile udp_only --preset paper-tuned"]
  agent-6:
    <<: *agent
    command: ["sh", "-c", "exec flock-agent --id 6 --domain 7 --swarm compose --dds-profile udp_only --preset paper-tuned"]
  agent-7:
    <<: *agent
    command: ["sh", "-c", "exec flock-agent --id 7 --domain 7 --swarm compose --dds-profile udp_only --preset paper-tuned"]

  # The monitor: waits for the 7 vehicles, sends START, prints progress and writes the run folder
  # (CSV, JSON, plots) to ./runs/compose on the host.
  monitor:
    <<: *flock
    depends_on: [agent-2, agent-3, agent-4, agent-5, agent-6, agent-7]
    user: "0:0"
    volumes:
      - ../runs:/runs
    command: ["sh", "-c", "exec flock-swarm --attach --vehicles 7 --duration 120 --out /runs/compose --domain 7 --swarm compose --dds-profile udp_only --preset paper-tuned"]

networks:
  swarm:
    driver: bridge
