#!/usr/bin/env bash
# Installs, with apt-get, exactly the Debian 12 packages handpose needs that are not yet installed.
# Run as root (or with sudo). Safe to run again: it does nothing when everything is present. clang and
# its runtimes build the sanitized tests and the fuzz harnesses (scripts/run-sanitized-tests.sh); munge
# and slurm-wlm run the one-node cluster of the Slurm tests (scripts/slurm/local-cluster.sh).
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libeigen3-dev libopencv-dev libceres-dev libopenmesh-dev
  libegl-dev libgles-dev libegl-mesa0 libgl1-mesa-dri
  libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev nlohmann-json3-dev libmatio-dev libtbb-dev libassimp-dev libpng-dev
  libopenni2-dev
  clang libclang-rt-14-dev
  jq
  munge slurm-wlm
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
