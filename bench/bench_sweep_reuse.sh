#!/usr/bin/env bash
# k_S/k_N sweep on one packing with the homogenization's set-up reused across
# k_S/k_N (the default) and made afresh for each (-linkfem_sweep_reuse 0), and
# optionally further configurations given as extra option strings.
# Usage: bench/bench_sweep_reuse.sh BUILD PACKING RATIO KSR_LIST REPEATS "CONFIG1" "CONFIG2" ...
#   each CONFIG is a string of linkfem options, e.g. "-linkfem_sweep_reuse 0".
# The configurations run interleaved (repeat 1 of each, then repeat 2, ...) so a
# change of the machine's load hits all of them alike. Prints, per configuration,
# the medians over the repeats of: the process wall time, and the sums over the
# rows of the CSV's t_assembly, t_solver_setup, t_solve and of the iterations;
# then the largest relative difference of D, E_avg, nu_avg between the first
# configuration's CSV and each other's (matrix entries relative to max |D|).
set -euo pipefail
BUILD=$1 PACK=$2 RATIO=$3 KSR=$4 REPEATS=$5
shift 5
here=$(cd "$(dirname "$0")" && pwd)
exe="$here/../$BUILD/linkfem"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export OMPI_MCA_ess_singleton_isolated=1
for rep in $(seq 1 "$REPEATS"); do
  c=0
  for config in "$@"; do
    c=$((c + 1))
    out="$work/c${c}_r${rep}"
    mkdir -p "$out"
    # shellcheck disable=SC2086
    /usr/bin/time -f "%e" -o "$out/time" "$exe" sweep --packings "$PACK" --ratio "$RATIO" --ksr "$KSR" \
      --out "$out/sweep.csv" --quiet -linkfem_count_modes 0 $config > /dev/null
  done
done
/usr/bin/python3 - "$work" "$REPEATS" "$@" <<'PY'
import csv, statistics, sys
work, reps, configs = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
def rows(c, r):
    return list(csv.DictReader(open(f"{work}/c{c}_r{r}/sweep.csv")))
print(f"{'configuration':44s} {'wall':>7s} {'assembly':>9s} {'set-up':>7s} {'solves':>7s} {'its':>5s}  (medians of {reps}, s)")
for c, name in enumerate(configs, 1):
    wall, asm, setup, solve, its = [], [], [], [], []
    for r in range(1, reps + 1):
        wall.append(float(open(f"{work}/c{c}_r{r}/time").read().split()[-1]))
        rr = rows(c, r)
        asm.append(sum(float(x["t_assembly"]) for x in rr))
        setup.append(sum(float(x["t_solver_setup"]) for x in rr))
        solve.append(sum(float(x["t_solve"]) for x in rr))
        its.append(sum(int(x[f"iterations{k}"]) for x in rr for k in range(1, 7)))
    m = statistics.median
    print(f"{name or '(default)':44s} {m(wall):7.2f} {m(asm):9.3f} {m(setup):7.3f} {m(solve):7.3f} {int(m(its)):5d}"
          f"   walls {' '.join(f'{w:.2f}' for w in wall)}")
base = rows(1, 1)
for c, name in enumerate(configs[1:], 2):
    other = rows(c, 1)
    worst = 0.0
    for a, b in zip(base, other):
        scale = max(abs(float(a[f"D{i}{j}"])) for i in range(1, 7) for j in range(1, 7))
        for i in range(1, 7):
            for j in range(1, 7):
                worst = max(worst, abs(float(a[f"D{i}{j}"]) - float(b[f"D{i}{j}"])) / scale)
        for k in ("E_avg", "nu_avg"):
            worst = max(worst, abs(float(a[k]) - float(b[k])) / abs(float(a[k])))
    print(f"largest relative difference, '{configs[0]}' vs '{name}': {worst:.2e}")
PY
