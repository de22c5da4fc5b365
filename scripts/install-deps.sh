#!/usr/bin/env bash
# Installs the Debian 12 packages crushband builds, tests and plots with.
# Idempotent: packages already present are skipped; apt-get runs only when something is missing.
# Arguments name further packages (scripts/install-client-deps.sh passes ParaView's).
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libeigen3-dev libboost-dev
  libdeal.ii-dev
  # An optimised BLAS under the FEM's UMFPACK (Debian's default is the reference one): its
  # factorisations take 0.58 of the time (22578 dofs, measured). Serial, so it adds no threads to
  # the assembly's.
  libopenblas0-serial
  libhdf5-openmpi-dev libopenmpi-dev
  # mpirun, and the orted that a process started without it (a singleton) runs MPI through: the
  # FEM's PETSc solvers start MPI in every run.
  openmpi-bin
  libgtest-dev libgmock-dev libbenchmark-dev
  libtomlplusplus-dev libcli11-dev nlohmann-json3-dev
  gnuplot-nox
  python3-meshio python3-h5py
)
packages+=("$@")

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -q
"${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
