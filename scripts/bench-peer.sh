#!/usr/bin/env bash
# `make bench-peer`: gaitlab against the peer baseline (../shared/peer: pymoo
# NSGA-II + MuJoCo's Python bindings + a Python CPG, one model per worker
# process) on the same exploration of ROBOTIS OP3, in one run: NSGA-II 20 × 3,
# 7 CPG parameters, 20-s trials on flat ground, 2 workers (configs/bench-op3.toml
# is gaitlab's side). Prints each one's simulated seconds per wall second
# and their ratio (goal: gaitlab ≥ 1.5 × the peer).
#
# Wall time: the peer's own (its pool of workers and the optimization); for
# gaitlab the whole `gaitlab explore` process (loading the robot and writing
# the store included). CPU time: of all their processes (user + system).
# Simulated time: every trial's, up to its fall. The two alternate ROUNDS
# times (default 2); the ratios are of each one's best round. The goal is on
# wall time; the CPU-time ratio tells what a busy machine does to it.
#
# GAITLAB=BINARY runs another build of gaitlab (e.g. to compare versions).
# Needs ../shared beside the checkout, python3 with venv, and PyPI once: the
# peer's environment (mujoco==3.17.0 pymoo==0.6.2 numpy) is installed in
# target/peer-venv (git-ignored) on the first run and reused after.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
peer="$root/../shared/peer"
op3="$root/../shared/robots/robotis_op3/scene.xml"
gaitlab=${GAITLAB:-$root/target/release/gaitlab}
venv="$root/target/peer-venv"
rounds=${ROUNDS:-2}
workers=2

for needed in "$peer/peer_explore.py" "$op3" "$gaitlab"; do
  if [ ! -f "$needed" ]; then
    echo "bench-peer: $needed is missing (../shared beside the checkout, and \`cargo build --release -p gaitlab\`)" >&2
    exit 1
  fi
done

requirements="mujoco==3.17.0 pymoo==0.6.2 numpy"
if [ "$(cat "$venv/requirements" 2>/dev/null)" != "$requirements" ]; then
  echo "bench-peer: installing the peer's environment in $venv ($requirements)" >&2
  rm -rf "$venv"
  python3 -m venv "$venv"
  # shellcheck disable=SC2086 # one word per requirement
  "$venv/bin/python" -m pip install --quiet $requirements
  # Written last: an interrupted install is redone next time.
  echo "$requirements" > "$venv/requirements"
fi
python="$venv/bin/python"
# No __pycache__ in ../shared.
export PYTHONDONTWRITEBYTECODE=1

scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT

# Prints "SIM WALL CPU TRIALS" of one peer exploration (its own figures).
run_peer() {
  "$python" "$peer/peer_explore.py" --model "$op3" --joint-map "$peer/op3_joint_map.json" \
    --pop 20 --gen 3 --workers "$workers" --slope 0 > "$scratch/peer.out"
  tail -n 1 "$scratch/peer.out" | "$python" -c '
import json, sys
r = json.loads(sys.stdin.read())
print(r["sim_per_wall"] * r["wall"], r["wall"], r["cpu"], r["trials"])'
}

# Prints "SIM WALL CPU TRIALS" of one gaitlab exploration.
run_gaitlab() {
  local store="$scratch/bench-op3.sqlite"
  rm -f "$store"
  local TIMEFORMAT='%R %U %S'
  { time "$gaitlab" explore "$root/configs/bench-op3.toml" --store "$store" \
      --workers "$workers" > "$scratch/gaitlab.out" 2>&1 \
      || { cat "$scratch/gaitlab.out" >&2; exit 1; }; } 2> "$scratch/gaitlab.time"
  "$gaitlab" export "$store" --table trials --out "$scratch/trials.csv"
  # shellcheck disable=SC2046 # wall, user, system seconds
  "$python" - "$scratch/trials.csv" $(cat "$scratch/gaitlab.time") <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
sim = sum(float(r["fall_time"] or r["duration"]) for r in rows)
wall, user, system = map(float, sys.argv[2:5])
print(sim, wall, user + system, len(rows))
PY
}

echo "OP3 exploration, NSGA-II 20 x 3, 7 CPG parameters, 20-s trials, $workers workers ($(nproc) cores, $(date -u +%Y-%m-%dT%H:%MZ))"
printf '%-6s %-8s %6s %11s %8s %8s %13s %12s %8s\n' round who trials "simulated s" "wall s" \
  "CPU s" "sim-s/wall-s" "sim-s/CPU-s" loadavg
declare -A best_wall=([peer]=0 [gaitlab]=0) best_cpu=([peer]=0 [gaitlab]=0)
max() { awk -v a="$1" -v b="$2" 'BEGIN { print (b > a ? b : a) }'; }
for round in $(seq 1 "$rounds"); do
  for who in peer gaitlab; do
    read -r sim wall cpu trials < <("run_$who")
    per_wall=$(awk -v s="$sim" -v t="$wall" 'BEGIN { printf "%.1f", s / t }')
    per_cpu=$(awk -v s="$sim" -v t="$cpu" 'BEGIN { printf "%.1f", s / t }')
    printf '%-6s %-8s %6d %11.1f %8.2f %8.2f %13s %12s %8s\n' "$round" "$who" "$trials" "$sim" \
      "$wall" "$cpu" "$per_wall" "$per_cpu" "$(cut -d' ' -f1 /proc/loadavg)"
    best_wall[$who]=$(max "${best_wall[$who]}" "$per_wall")
    best_cpu[$who]=$(max "${best_cpu[$who]}" "$per_cpu")
  done
done
awk -v g="${best_wall[gaitlab]}" -v p="${best_wall[peer]}" -v gc="${best_cpu[gaitlab]}" \
  -v pc="${best_cpu[peer]}" 'BEGIN {
  printf "best sim-s per wall-s: gaitlab %.1f, peer %.1f: gaitlab/peer = %.2f (goal >= 1.5)\n", g, p, g / p
  printf "best sim-s per CPU-s:  gaitlab %.1f, peer %.1f: gaitlab/peer = %.2f\n", gc, pc, gc / pc
}'
