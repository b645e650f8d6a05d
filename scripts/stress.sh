#!/bin/sh
# The whole ctest suite RUNS times in a row (default 5) at -j JOBS (default 4),
# under `nice -n 5`, while a second build of the same sources runs beside it
# (its own build folder BUILD-load, one job, no compiler cache, started again
# whenever it ends). Parallel tests on a loaded machine are where tests that
# share a session or temporary folder race (docs/robustness.md, "The suite
# under load").
#
#   scripts/stress.sh BUILD [RUNS] [JOBS] [CTEST OPTIONS...]
#
# BUILD is a configured and built folder of this source tree. Each run's
# ctest output goes to BUILD/stress-N.log; one line per run (passed, failed,
# seconds, the failed tests) goes to stdout. Exit status 1 if any test failed.
set -u
[ $# -ge 1 ] || { echo "usage: $0 BUILD [RUNS] [JOBS] [CTEST OPTIONS...]" >&2; exit 2; }
build=$(cd "$1" && pwd) || exit 2
runs=${2:-5}
jobs=${3:-4}
shift $(($# < 3 ? $# : 3))
src=$(cd "$(dirname "$0")/.." && pwd)
load=$build-load

# The load: in a session of its own, so that it is stopped as one group.
# shellcheck disable=SC2016
setsid sh -c '
  while :; do
    rm -rf "$1"
    cmake -S "$2" -B "$1" -DCMAKE_BUILD_TYPE=Release >/dev/null 2>&1 &&
      CCACHE_DISABLE=1 nice -n 5 cmake --build "$1" -j1 >/dev/null 2>&1
    echo "load build ended $(date -u +%H:%M:%S)"
  done' load "$load" "$src" > "$build/stress-load.log" 2>&1 &
loader=$!
trap 'kill -TERM -"$loader" 2>/dev/null; wait "$loader"; rm -rf "$load"' EXIT
trap 'exit 130' INT TERM

status=0
i=1
while [ "$i" -le "$runs" ]; do
  t0=$(date +%s)
  (cd "$build" && nice -n 5 ctest -j"$jobs" --output-on-failure "$@") > "$build/stress-$i.log" 2>&1 || status=1
  t1=$(date +%s)
  summary=$(grep -E "tests passed, [0-9]+ tests failed out of" "$build/stress-$i.log")
  failed=$(sed -n '/The following tests FAILED/,$p' "$build/stress-$i.log" | grep -E "^\s+[0-9]+ - " | tr -s ' ' | tr '\n' ';')
  echo "run $i: $(date -u -d "@$t0" +%H:%M:%S)-$(date -u -d "@$t1" +%H:%M:%S) UTC, $((t1 - t0)) s: $summary${failed:+ FAILED:$failed}"
  i=$((i + 1))
done
exit $status
