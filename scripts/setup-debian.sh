#!/usr/bin/env bash
# Installs every Debian 12 package hitch needs to build, test, fuzz and run.
# Idempotent: when all packages are present it returns after one dpkg query and a file check.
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
  systemd python3-gps shellcheck python3-yaml
  libwebsocketpp-dev libasio-dev chromium
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

# Node and npm for the tests with Foxglove's official clients: Debian's unless a node is
# already installed (another node package would conflict with Debian's npm).
if ! command -v npm >/dev/null 2>&1; then missing+=(nodejs npm); fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The Node packages the tests use, exactly as tools/node/package-lock.json pins them; again
# only when the lockfile is newer than the installed tree.
node_dir="$(cd "$(dirname "$0")/.." && pwd)/tools/node"
if [ ! -f "$node_dir/node_modules/.package-lock.json" ] ||
   [ "$node_dir/package-lock.json" -nt "$node_dir/node_modules/.package-lock.json" ]; then
  echo "setup: npm ci in tools/node"
  (cd "$node_dir" && npm ci --no-audit --no-fund --loglevel=error)
fi
