#!/usr/bin/env bash
# The git-ignored virtual environment of the Python package (target/python-venv):
# maturin to build the wheel, pytest to test it, numpy/pandas for its tables,
# matplotlib/tqdm for the example and progress bars. Idempotent: installs
# only what is missing. Prints the venv's python.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
venv="$root/target/python-venv"
packages=(maturin pytest numpy pandas matplotlib tqdm)
command -v python3 >/dev/null || { echo "setup-python-venv: python3 is needed" >&2; exit 1; }
if [ ! -x "$venv/bin/python" ]; then
  echo "setup-python-venv: creating $venv" >&2
  python3 -m venv "$venv"
fi
if ! "$venv/bin/python" -c "import maturin, pytest, numpy, pandas, matplotlib, tqdm" 2>/dev/null; then
  echo "setup-python-venv: installing ${packages[*]}" >&2
  "$venv/bin/python" -m pip install --quiet --disable-pip-version-check "${packages[@]}"
fi
echo "$venv/bin/python"
