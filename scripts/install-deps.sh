#!/usr/bin/env bash
# Installs every Debian 12 package focusjet needs (idempotent; run as root).
#   bash scripts/install-deps.sh            build (with MPI) + tests + figures
#   bash scripts/install-deps.sh --petsc    also PETSc (the optional linear-solver backend)
#   bash scripts/install-deps.sh --bench    also LIGGGHTS and FreeFEM (side-by-side benchmarks)
set -euo pipefail
pkgs=(build-essential cmake pkg-config git clang libclang-rt-14-dev clang-format
      libeigen3-dev libsuitesparse-dev libhdf5-dev libgsl-dev zlib1g-dev
      libcli11-dev libtomlplusplus-dev nlohmann-json3-dev
      libgtest-dev libgmock-dev libbenchmark-dev
      libopenmpi-dev openmpi-bin
      python3 python3-numpy python3-matplotlib)
for a in "$@"; do
  case "$a" in
    --petsc) pkgs+=(petsc-dev) ;;
    --bench) pkgs+=(liggghts freefem++) ;;
    *) echo "install-deps.sh: unknown option $a (allowed: --petsc --bench)" >&2; exit 2 ;;
  esac
done
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#pkgs[@]} packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO=sudo
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
