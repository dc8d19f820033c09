#!/usr/bin/env bash
# install every build, test and run dependency of cablesim from Debian's archive.
# safe to run more than once: apt-get skips what is already installed.
set -euo pipefail
packages=(
  build-essential cmake pkg-config
  libmujoco-dev libeigen3-dev libxsmm-dev libnlopt-cxx-dev libyaml-cpp-dev
  libosmesa6-dev ffmpeg libgtest-dev libbenchmark-dev
  python3 python3-matplotlib python3-numpy python3-yaml pybind11-dev python3-dev
  chromium slurmctld slurmd slurm-client munge
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
echo "cablesim dependencies installed"
