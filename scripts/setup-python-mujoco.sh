#!/usr/bin/env bash
# Installs MuJoCo's Python bindings (the version of third_party's library)
# for python3, for the test of the MuJoCo-Python example worker
# (examples/external/mujoco_worker.py). Idempotent. Without them that test
# skips with a message (under CI=true it fails), so a machine without pip
# or network still runs every other test.
set -euo pipefail
version=3.17.0
if python3 -c "import mujoco, sys; sys.exit(mujoco.__version__ != '$version')" 2>/dev/null; then
  exit 0
fi
echo "setup-python-mujoco: installing mujoco==$version for $(command -v python3)" >&2
python3 -m pip install --quiet "mujoco==$version" 2>/dev/null ||
  python3 -m pip install --quiet --user --break-system-packages "mujoco==$version" ||
  echo "setup-python-mujoco: pip could not install it; the MuJoCo-Python worker test will skip" >&2
