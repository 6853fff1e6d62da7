#!/usr/bin/env bash
# Installs the Debian 12 packages certnav builds and tests with, when any is missing.
# Safe to run repeatedly: it does nothing when every package is already present.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libcgal-dev libgmp-dev libmpfr-dev
  libsundials-dev libompl-dev libboost-filesystem-dev libceres-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  nlohmann-json3-dev libcli11-dev libfmt-dev libtbb-dev
  libyaml-cpp-dev libstb-dev libssl-dev zlib1g-dev
  python3 ompl-demos gnuplot-nox chromium parallel clang-format
  python3-dev pybind11-dev python3-pybind11 python3-numpy python3-pytest python3-matplotlib
  slurm-wlm munge  # tests/slurm/ starts daemons of its own; the packaged services are not used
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

echo "install-deps: installing ${missing[*]}" >&2
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get -o DPkg::Lock::Timeout=600 update -qq
"${sudo_cmd[@]}" apt-get -o DPkg::Lock::Timeout=600 install -y -qq --no-install-recommends "${missing[@]}"
