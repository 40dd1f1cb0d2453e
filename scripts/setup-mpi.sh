#!/usr/bin/env bash
# Installs what the optional `mpi` cargo feature builds and runs on: Open MPI
# (mpirun, mpicc, headers) and libclang (the mpi crate generates its
# bindings from the system's mpi.h). Debian/Ubuntu packages; idempotent.
# See docs/mpi.md.
set -euo pipefail
cd "$(dirname "$0")"
bash apt-packages.sh setup-mpi openmpi-bin libopenmpi-dev libclang-dev clang || {
  echo "setup-mpi: or any MPI with mpicc on PATH, and libclang" >&2
  exit 1
}
echo "setup-mpi: $(mpirun --version | head -n 1)" >&2
