#!/bin/bash
# Benchmark of the packing generator: wall time and quality for
# N = 1e3, 1e4, 1e5 (and 1e6 with --big), medians over repeats (different
# seeds) for the small sizes. Not a test: results go to bench/RESULTS.md by hand.
#
#   bench/bench_pack.sh [LINKFEM_EXE] [--big]
set -euo pipefail
EXE=${1:-build/linkfem}
BIG=${2:-}
THREADS=${THREADS:-2}
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT

run() {  # n seeds...
  local n=$1; shift
  for seed in "$@"; do
    "$EXE" pack --n "$n" --seed "$seed" --out "$TMP/p.txt" --json --quiet --threads "$THREADS" > "$TMP/r_${n}_${seed}.json"
  done
  /usr/bin/python3 - "$n" "$TMP" "$@" <<'PY'
import json, statistics, sys
n, tmp, seeds = sys.argv[1], sys.argv[2], sys.argv[3:]
reps = [json.load(open("%s/r_%s_%s.json" % (tmp, n, s))) for s in seeds]
med = lambda k: statistics.median(r[k] for r in reps)
print("| %8s | %d | %.2f | %.2f–%.2f | %.2f | %.4f | %.3f | %.3f | %.1e | %d |" % (
    n, len(reps), med("wall_s"), min(r["wall_s"] for r in reps), max(r["wall_s"] for r in reps), med("cpu_s"),
    med("phi"), med("z_nonrattler"), med("rattler_fraction"), max(r["max_overlap_R"] for r in reps),
    med("iterations")))
PY
}

echo "| N | runs | median wall s | range s | median CPU s | median φ | median z (no rattlers) | rattler fraction | max overlap/R | median FIRE iterations |"
echo "|---|---|---|---|---|---|---|---|---|---|"
run 1000 1 2 3 4 5
run 10000 1 2 3
run 100000 1 2
if [ "$BIG" = "--big" ]; then run 1000000 1; fi
