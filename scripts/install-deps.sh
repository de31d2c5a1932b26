#!/usr/bin/env bash
# Installs the Debian 12 packages the project needs (as root). Skips apt when all are present.
set -euo pipefail
packages=(
  build-essential cmake g++ git pkg-config
  libeigen3-dev libspdlog-dev libfmt-dev libcli11-dev nlohmann-json3-dev libwebsocketpp-dev libasio-dev
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  cyclonedds-dev cyclonedds-tools
  libgtest-dev libgmock-dev libbenchmark-dev
  clang libclang-rt-14-dev
  python3 python3-matplotlib python3-numpy python3-websockets chromium
  iproute2 procps openssl libssl-dev
  debootstrap
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} Debian packages present"
  exit 0
fi
if [ "$(id -u)" -ne 0 ]; then
  echo "install-deps: missing packages (${missing[*]}); run as root or install them with apt-get" >&2
  exit 1
fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -q
apt-get install -y -q "${missing[@]}"
