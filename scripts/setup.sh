#!/usr/bin/env bash
# Installs every Debian package buckle needs (only what is missing). Idempotent and quiet;
# runs apt-get as root, or through sudo otherwise. `apt-get update` runs at most once.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libeigen3-dev libsuitesparse-dev libspectra-dev liblapack-dev libblas-dev libopenblas-pthread-dev
  libhdf5-dev hdf5-tools libssl-dev libnlopt-dev libnlopt-cxx-dev
  libtomlplusplus-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libboost-dev   # boost/random/sobol.hpp (header-only): the sobol_sequence sweep
  python3 python3-numpy python3-h5py python3-matplotlib python3-pytest
  python3-dev pybind11-dev python3-pybind11 python3-scipy python3-openturns   # the Python module (python/) and its examples
  clang libclang-rt-14-dev libomp-dev   # the fuzz build (tests/fuzz): libFuzzer, sanitizers, OpenMP for clang
  octave octave-control   # oracles of the controller designs (dlqe, dare: tests/scripts)
)
if [[ "${BUCKLE_WITH_MPI:-0}" == "1" ]]; then
  packages+=(libopenmpi-dev openmpi-bin)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [[ ${#missing[@]} -eq 0 ]]; then
  exit 0
fi

if [[ $(id -u) -eq 0 ]]; then
  as_root=()
elif command -v sudo >/dev/null 2>&1; then
  as_root=(sudo)
else
  echo "setup.sh: these packages are missing and neither root nor sudo is available:" >&2
  echo "  ${missing[*]}" >&2
  exit 1
fi

echo "setup.sh: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
"${as_root[@]}" apt-get update -qq
"${as_root[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
