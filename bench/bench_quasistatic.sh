#!/usr/bin/env bash
# Quasi-static tension of a periodic cell (issue 9): the rotation study's
# material (k_N = 1, k_S = 0.25, eps0 1e-4, epsf 5e-4, c0 2e-4, I_R 1.05),
# uniaxial tension along x to 3e-3 in 150 nominal steps (env STEPS: another
# count; 600 for N >= 1e4, where 2e-5 per step makes Newton fail at the damage
# onset), stop at 1 % of the peak. Env INTEGRATION=implicit|implex: another integration than the
# default (auto);
# KEEP=FOLDER: keep the run's deck, steps.csv and stdout.
# Wall time, committed steps, Newton and Krylov iterations, cuts, time per step
# and per Newton iteration, the -log_view times of the SNES phases, peak memory,
# and from the run's summary: Krylov iterations and preconditioner set-ups per
# Newton iteration, the shares of assembly, set-up and Krylov in the solver; and
# the wall time of one elastic homogenization of the same cell, run right
# after, with the run's cost in those units.
# Usage: bench/bench_quasistatic.sh [BUILD] [N] [MAX_STEPS] [extra linkfem options]
#   MAX_STEPS 0: to the end (failure); K: stop after K committed steps.
# The packing is generated once (linkfem pack, seed 1) and cached in bench/data/.
# Output: one CSV line on stdout (appended to bench/results/quasistatic.csv).
set -euo pipefail
BUILD=${1:-build}
N=${2:-10000}
MAX_STEPS=${3:-0}
shift $(( $# < 3 ? $# : 3 )) || true
EXTRA=("$@")
here=$(cd "$(dirname "$0")" && pwd)
exe="$here/../$BUILD/linkfem"
mkdir -p "$here/data" "$here/results"
out="$here/results/quasistatic.csv"
pack="$here/data/pack_n${N}_s1.txt"
[ -f "$pack" ] || "$exe" pack --n "$N" --seed 1 --out "$pack" --quiet > /dev/null
dir=$(mktemp -d)
cat > "$dir/deck.in" <<DECK
Analysis quasistatic stop_ratio 0.01 vtk_every 0 checkpoint_every 0 integration ${INTEGRATION:-auto}
Packing file "$pack"
Links ratio 1.05 material 1
Material 1 LinkDamagePlastic kn 1.0 ks 0.25 eps0 1e-4 epsf 5e-4 c0 2e-4
Load uniaxial angles 0 0 strain 3e-3 steps ${STEPS:-150}
Output dir "$dir/out"
DECK
stop=()
[ "$MAX_STEPS" -gt 0 ] && stop=(-linkfem_stop_after_step "$MAX_STEPS")
t0=$(date +%s.%N)
rc=0
/usr/bin/time -f "%M" -o "$dir/rss" "$exe" "$dir/deck.in" -log_view ":$dir/log.txt" "${stop[@]}" "${EXTRA[@]}" \
  > "$dir/stdout" 2>&1 || rc=$?
t1=$(date +%s.%N)
# One elastic homogenization of the same cell (D_e, six load cases, default
# solver), back to back: the run's cost in its units (issue 19: goal <= 30).
cat > "$dir/homog.in" <<DECK
Analysis homogenization
Packing file "$pack"
Links ratio 1.05 material 1
Material 1 LinkElastic kn 1.0 ks 0.25
Output dir "$dir/homog"
DECK
h0=$(date +%s.%N)
"$exe" "$dir/homog.in" > "$dir/homog.stdout" 2>&1
h1=$(date +%s.%N)
header="n,nominal_steps,max_steps,extra,rc,wall_s,steps,snes_its,ksp_its,cuts,s_per_step,s_per_newton,snes_solve_s,jacobian_s,function_s,pc_setup_s,ksp_solve_s,peak_rss_mb,peak_stress,end_over_peak,solver,krylov_per_newton,setups_per_newton,assembly_share,setup_share,krylov_share,homogenization_s,cost_in_homogenizations"
# A results file with other columns is kept under another name, not appended to.
if [ -f "$out" ] && [ "$(head -1 "$out")" != "$header" ]; then mv "$out" "$out.$(date +%Y%m%d%H%M%S)"; fi
[ -f "$out" ] || echo "$header" > "$out"
/usr/bin/python3 - "$dir" "$N" "${STEPS:-150}" "$MAX_STEPS" "${EXTRA[*]:-}" "$rc" "$t0" "$t1" "$h0" "$h1" <<'PY' | tee -a "$out"
import csv, re, sys
d, n, nominal, ms, extra, rc, t0, t1, h0, h1 = sys.argv[1:11]
rows = list(csv.DictReader(open(f"{d}/out/steps.csv")))
wall = float(t1) - float(t0)
snes = sum(int(r["snes_its"]) for r in rows); ksp = sum(int(r["ksp_its"]) for r in rows)
cuts = sum(int(r["cuts"]) for r in rows)
s = [abs(float(r["S_load"])) for r in rows]
ev = {}
for line in open(f"{d}/log.txt"):
    f = line.split()
    if len(f) > 4 and f[0] in ("SNESSolve", "SNESJacobianEval", "SNESFunctionEval", "PCSetUp", "KSPSolve"):
        ev[f[0]] = float(f[3])
solver = next((l.split(",")[-1].strip() for l in open(f"{d}/stdout") if l.startswith("quasistatic:")), "")
rss = int(open(f"{d}/rss").read().split()[-1]) / 1024
work = next((l for l in open(f"{d}/stdout") if l.startswith("solver work:")), "")
m = re.search(r"\(([\d.]+) per Newton iteration\), \d+ preconditioner set-ups \(([\d.]+) per Newton.*?"
              r"(\d+) % assembly, (\d+) % preconditioner set-up, (\d+) % Krylov", work)
shares = list(m.groups()) if m else ["", "", "", "", ""]
g = lambda k: round(ev.get(k, 0.0), 2)
print(",".join(str(x) for x in [n, nominal, ms, '"' + extra + '"', rc, round(wall, 1), len(rows), snes, ksp, cuts,
      round(wall / max(len(rows), 1), 3), round(wall / max(snes, 1), 4), g("SNESSolve"), g("SNESJacobianEval"),
      g("SNESFunctionEval"), g("PCSetUp"), g("KSPSolve"), round(rss, 1), f"{max(s):.6e}",
      f"{s[-1] / max(s):.4f}", '"' + solver + '"'] + shares +
      [round(float(h1) - float(h0), 2), round(wall / max(float(h1) - float(h0), 1e-9), 1)]))
PY
# KEEP=FOLDER: keep the deck, the step table and stdout of the run there.
if [ -n "${KEEP:-}" ]; then mkdir -p "$KEEP" && cp "$dir/deck.in" "$dir/out/steps.csv" "$dir/stdout" "$KEEP/"; fi
rm -rf "$dir"
