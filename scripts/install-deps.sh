#!/usr/bin/env bash
# Install what tellin needs on Debian 12 (skips what is already there).
set -euo pipefail
pkgs=(g++ cmake make libeigen3-dev libboost-dev libhdf5-dev doctest-dev libfmt-dev libcli11-dev
      libtomlplusplus-dev libxxhash-dev libxsimd-dev libopenmpi-dev openmpi-bin clang-format clang-tidy python3-matplotlib
      python3-h5py python3-numpy)
missing=()
for p in "${pkgs[@]}"; do dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p"); done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=; [ "$(id -u)" -ne 0 ] && SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}"
fi
