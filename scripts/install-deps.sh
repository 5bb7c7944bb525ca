#!/usr/bin/env bash
# Installs the Debian 12 packages bagflow needs (docs/design.md, "Dependencies"). Idempotent: packages already present are skipped,
# and apt is only touched when something is missing.
set -euo pipefail

packages=(
  build-essential cmake ninja-build ccache pkg-config
  sumo
  coinor-libclp-dev coinor-libipopt-dev
  libsdpa-dev
  libeigen3-dev libboost-graph-dev libfmt-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3 python3-jsonschema
  gnuplot-nox
  clang-format
  clang
  openmpi-bin libopenmpi-dev
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ "${#missing[@]}" -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
