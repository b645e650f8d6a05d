#!/usr/bin/env bash
# Elastic homogenization benchmark (issue 9): wall time per phase, peak memory,
# iterations and solver, for N particles at interaction ratio I_R.
# Usage: bench/bench_homogenization.sh [BUILD] "N1 N2 ..." "IR1 IR2 ..." [REPEATS] [extra linkfem options]
# Packings are generated once (linkfem pack, seed 1) and cached in bench/data/.
# Output: one CSV line per run on stdout (and bench/results/homogenization.csv),
# with the phases against the memory bandwidth measured in the same run
# (-linkfem_hardware_bound: triad, SpMV of the stored matrix as a fraction of
# it, the assembly's bytes per second as a fraction, the solves and the solver
# set-up in SpMV units).
set -euo pipefail
BUILD=${1:-build}
NS=${2:-"1000 10000"}
RATIOS=${3:-"1.05 1.3"}
REPEATS=${4:-3}
shift $(( $# < 4 ? $# : 4 )) || true
EXTRA=("$@")
here=$(cd "$(dirname "$0")" && pwd)
exe="$here/../$BUILD/linkfem"
mkdir -p "$here/data" "$here/results"
out="$here/results/homogenization.csv"
echo "n,ratio,repeat,wall_s,peak_rss_mb,n_particles,n_links,solver,iterations,assembly_s,solver_setup_s,solve_s,model_setup_s,read_s,E_avg,nu_avg,triad_GBps,spmv_ms,spmv_of_bound,assembly_of_bound,solve_in_spmv,spmv_per_iteration,setup_in_spmv" | tee "$out"
for n in $NS; do
  pack="$here/data/pack_n${n}_s1.txt"
  [ -f "$pack" ] || "$exe" pack --n "$n" --seed 1 --out "$pack" --quiet > /dev/null
  for ir in $RATIOS; do
    deck=$(mktemp --suffix=.in)
    printf 'Analysis homogenization\nPacking file "%s"\nLinks ratio %s material 1\nMaterial 1 LinkElastic kn 1 ks 0.25\n' \
      "$pack" "$ir" > "$deck"
    for rep in $(seq 1 "$REPEATS"); do
      dir=$(mktemp -d)
      /usr/bin/time -f "%e %M" -o "$dir/time" "$exe" "$deck" -o "$dir" -linkfem_count_modes 0 -linkfem_hardware_bound "${EXTRA[@]}" > /dev/null
      read -r wall rss < "$dir/time"
      /usr/bin/python3 - "$dir/homogenization.json" "$n" "$ir" "$rep" "$wall" "$rss" <<'PY' | tee -a "$out"
import json, sys
j = json.load(open(sys.argv[1])); t = j["timings"]; h = j["hardware"]
n, ir, rep, wall, rss = sys.argv[2:7]
# The wall without the hardware-bound measurement, and the run's own peak (before
# the triad's arrays), not time's.
print(",".join(str(x) for x in [n, ir, rep, round(float(wall) - t.get("hardware_bound", 0), 2),
      round(j["memory"]["peak_rss_max_rank"], 1), j["n_particles"], j["n_links"],
      '"' + j["solver"] + '"', max(j["iterations"]), round(t.get("assembly", 0), 4),
      round(t.get("solver_setup", 0), 4), round(t.get("solve", 0), 4), round(t.get("model_setup", 0), 4),
      round(t.get("read_input", 0), 4), round(j["E_avg"], 6), round(j["nu_avg"], 6),
      round(h["triad_GBps"], 2), round(1e3 * h["spmv_s"], 3), round(h["spmv_fraction_of_bound"], 3),
      round(h["assembly_fraction_of_bound"], 4), round(h["solve_in_spmv"], 1), round(h["spmv_per_iteration"], 2),
      round(h["solver_setup_in_spmv"], 1)]))
PY
      rm -rf "$dir"
    done
    rm -f "$deck"
  done
done
