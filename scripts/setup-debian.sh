#!/usr/bin/env bash
# Installs every Debian 12 package hitch needs to build, test, fuzz and run.
# Idempotent: when all packages are present it returns after one dpkg query.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  clang clang-16 libclang-rt-16-dev lld
  libeigen3-dev libsuitesparse-dev
  cyclonedds-dev cyclonedds-tools
  coinor-libipopt-dev
  libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libfmt-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3-matplotlib python3-numpy gnuplot-nox
  gpsd gpsd-clients socat can-utils
  libssl-dev libexpat1-dev openssl valgrind python3-jsonschema
  slurm-wlm munge
  systemd python3-gps shellcheck
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "setup: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
