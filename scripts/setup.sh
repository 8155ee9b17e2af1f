#!/usr/bin/env bash
# Installs every Debian 12 package osclab needs. Idempotent: does nothing when all are present.
set -euo pipefail

packages=(
    build-essential cmake g++
    libsimbody-dev libeigen3-dev libsundials-dev libyaml-cpp-dev
    nlohmann-json3-dev                # the sidecar JSON, escaped
    libgtest-dev googletest libbenchmark-dev
    gnuplot-nox fonts-dejavu-core
    liborocos-kdl-dev libmujoco-dev   # the benchmark peers and their cross-check tests
)

missing=()
for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
    echo "setup: all ${#packages[@]} packages present"
    exit 0
fi

echo "setup: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
