#!/usr/bin/env bash
# Elastic homogenization benchmark (issue 9): wall time per phase, peak memory,
# iterations and solver, for N particles at interaction ratio I_R.
# Usage: bench/bench_homogenization.sh [BUILD] "N1 N2 ..." "IR1 IR2 ..." [REPEATS] [extra linkfem options]
# Packings are generated once (linkfem pack, seed 1) and cached in bench/data/.
# Output: one CSV line per run on stdout (and bench/results/homogenization.csv).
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
echo "n,ratio,repeat,wall_s,peak_rss_mb,n_particles,n_links,solver,iterations,assembly_s,solver_setup_s,solve_s,model_setup_s,read_s,E_avg,nu_avg" | tee "$out"
for n in $NS; do
  pack="$here/data/pack_n${n}_s1.txt"
  [ -f "$pack" ] || "$exe" pack --n "$n" --seed 1 --out "$pack" --quiet > /dev/null
  for ir in $RATIOS; do
    deck=$(mktemp --suffix=.in)
    printf 'Analysis homogenization\nPacking file "%s"\nLinks ratio %s material 1\nMaterial 1 LinkElastic kn 1 ks 0.25\n' \
      "$pack" "$ir" > "$deck"
    for rep in $(seq 1 "$REPEATS"); do
      dir=$(mktemp -d)
      /usr/bin/time -f "%e %M" -o "$dir/time" "$exe" "$deck" -o "$dir" -linkfem_count_modes 0 "${EXTRA[@]}" > /dev/null
      read -r wall rss < "$dir/time"
      /usr/bin/python3 - "$dir/homogenization.json" "$n" "$ir" "$rep" "$wall" "$rss" <<'PY' | tee -a "$out"
import json, sys
j = json.load(open(sys.argv[1])); t = j["timings"]
n, ir, rep, wall, rss = sys.argv[2:7]
print(",".join(str(x) for x in [n, ir, rep, wall, round(int(rss) / 1024, 1), j["n_particles"], j["n_links"],
      '"' + j["solver"] + '"', max(j["iterations"]), round(t.get("assembly", 0), 4),
      round(t.get("solver_setup", 0), 4), round(t.get("solve", 0), 4), round(t.get("model_setup", 0), 4),
      round(t.get("read_input", 0), 4), round(j["E_avg"], 6), round(j["nu_avg"], 6)]))
PY
      rm -rf "$dir"
    done
    rm -f "$deck"
  done
done
