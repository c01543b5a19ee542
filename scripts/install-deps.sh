#!/usr/bin/env bash
# Installs every Debian 12 package focusjet needs (idempotent; run as root).
#   bash scripts/install-deps.sh            build (with MPI) + tests + figures + the main job
#   bash scripts/install-deps.sh --petsc    also PETSc (the optional linear-solver backend)
#   bash scripts/install-deps.sh --bench    also LIGGGHTS and FreeFEM (side-by-side benchmarks)
#   bash scripts/install-deps.sh --list     print the packages (one a line) and install nothing
set -euo pipefail
pkgs=(build-essential cmake pkg-config git clang libclang-rt-14-dev clang-format
      libeigen3-dev libsuitesparse-dev libhdf5-dev libgsl-dev zlib1g-dev
      libcli11-dev libtomlplusplus-dev nlohmann-json3-dev
      libgtest-dev libgmock-dev libbenchmark-dev
      libopenmpi-dev openmpi-bin
      python3 python3-numpy python3-matplotlib python3-h5py python3-h5py-serial)
# The Python packages are the ones analysis/ imports; every script runs Debian's /usr/bin/python3.
# tests/foundation/python_imports_test.py checks that every module a tracked *.py imports is the
# standard library's, the repository's or a package listed here.
list=0
for a in "$@"; do
  case "$a" in
    --petsc) pkgs+=(petsc-dev) ;;
    --bench) pkgs+=(liggghts freefem++) ;;
    --list) list=1 ;;
    *) echo "install-deps.sh: unknown option $a (allowed: --petsc --bench --list)" >&2; exit 2 ;;
  esac
done
if [ "$list" -eq 1 ]; then
  printf '%s\n' "${pkgs[@]}"
  exit 0
fi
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
