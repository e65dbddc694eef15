#!/usr/bin/env bash
# Installs the Debian 12 packages the build, tests and demo need, only those missing.
# Runs apt-get as root (or through sudo); `apt-get update` first, as a fresh machine needs.
set -euo pipefail
pkgs=(yade libeigen3-dev libboost-python1.74-dev libboost-numpy1.74-dev libcgal-dev
      googletest libgtest-dev cmake ninja-build g++ python3-pytest python3-numpy
      python3-matplotlib python3-tqdm python3-vtk9 valgrind clang-format openmpi-bin python3-mpi4py)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "install-deps: installing ${missing[*]}"
if [ "$(id -u)" -eq 0 ]; then sudo=(); elif command -v sudo >/dev/null; then sudo=(sudo); else
  echo "install-deps: need root (or sudo) to apt-get install: ${missing[*]}" >&2; exit 1; fi
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update -q
"${sudo[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
