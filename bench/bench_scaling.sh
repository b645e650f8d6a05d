#!/usr/bin/env bash
# Strong scaling of the elastic homogenization (issue 6): the same cell on
# P = 1, 2, ... ranks; wall time per phase (rank 0's clock), peak memory of
# the largest rank and of all ranks together (reported by linkfem itself).
# Usage: bench/bench_scaling.sh [BUILD] [N] [I_R] [REPEATS] ["P1 P2 ..."] [extra linkfem options]
# The packing is generated once (linkfem pack, seed 1) and cached in bench/data/.
# Output: one CSV line per run on stdout (and bench/results/scaling.csv).
set -euo pipefail
BUILD=${1:-build}
N=${2:-100000}
RATIO=${3:-1.05}
REPEATS=${4:-3}
PS=${5:-"1 2"}
shift $(( $# < 5 ? $# : 5 )) || true
EXTRA=("$@")
here=$(cd "$(dirname "$0")" && pwd)
exe="$here/../$BUILD/linkfem"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
mkdir -p "$here/data" "$here/results"
out="$here/results/scaling.csv"
pack="$here/data/pack_n${N}_s1.txt"
[ -f "$pack" ] || "$exe" pack --n "$N" --seed 1 --out "$pack" --quiet > /dev/null
deck=$(mktemp --suffix=.in)
printf 'Analysis homogenization\nPacking file "%s"\nLinks ratio %s material 1\nMaterial 1 LinkElastic kn 1 ks 0.25\n' \
  "$pack" "$RATIO" > "$deck"
echo "n,ratio,ranks,repeat,wall_s,read_s,model_setup_s,assembly_s,solver_setup_s,solve_s,output_s,iterations,solver,peak_rss_max_rank_mb,peak_rss_sum_mb,setup_peak_rss_max_rank_mb,setup_peak_rss_sum_mb,E_avg" | tee "$out"
for rep in $(seq 1 "$REPEATS"); do
  for p in $PS; do
    dir=$(mktemp -d)
    t0=$(date +%s.%N)
    mpirun -np "$p" --oversubscribe --bind-to none "$exe" "$deck" -o "$dir" -linkfem_count_modes 0 "${EXTRA[@]}" > /dev/null
    t1=$(date +%s.%N)
    /usr/bin/python3 - "$dir/homogenization.json" "$N" "$RATIO" "$p" "$rep" "$t0" "$t1" <<'PY' | tee -a "$out"
import json, sys
j = json.load(open(sys.argv[1])); t = j["timings"]; m = j["memory"]
n, ir, p, rep, t0, t1 = sys.argv[2:8]
g = lambda k: round(t.get(k, 0), 3)
print(",".join(str(x) for x in [n, ir, p, rep, round(float(t1) - float(t0), 2), g("read_input"), g("model_setup"),
      g("assembly"), g("solver_setup"), g("solve"), g("output"), max(j["iterations"]), '"' + j["solver"] + '"',
      round(m["peak_rss_max_rank"], 1), round(m["peak_rss_sum"], 1), round(m.get("setup_peak_rss_max_rank", 0), 1),
      round(m.get("setup_peak_rss_sum", 0), 1), round(j["E_avg"], 8)]))
PY
    rm -rf "$dir"
  done
done
rm -f "$deck"
