#!/bin/sh
# Build the libFuzzer targets with clang (-fsanitize=fuzzer,address,undefined)
# and run each for a bounded time.
#
#   fuzz/run.sh [SECONDS_PER_TARGET] [TARGET...]   (default 120 s; deck packing checkpoint)
#
# Build and corpora go to $LINKFEM_FUZZ_BUILD (default build-fuzz/ in the
# source tree); the seeds (tests/bad_inputs, inputs, tests/data) are only read.
# A crash leaves its input as build-fuzz/crash-<target>-*; reproduce it with
#   build-fuzz/fuzz_deck build-fuzz/crash-deck-...
# The last lines of each log (build-fuzz/<target>.log) give the executions.
# fuzz_checkpoint (the restart reader) links the Release library of
# $LINKFEM_BUILD (default build/; make it first), with the reader itself
# (src/analysis/quasistatic_checkpoint.cpp) compiled instrumented.
set -eu
seconds=${1:-120}
[ $# -gt 0 ] && shift
targets=${*:-deck packing checkpoint}
src=$(cd "$(dirname "$0")/.." && pwd)
build=${LINKFEM_FUZZ_BUILD:-$src/build-fuzz}
cxx=${CXX:-clang++}
mkdir -p "$build"

flags="-std=c++20 -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
       -fno-omit-frame-pointer -I$src/src $(pkg-config --cflags eigen3)"
util="$src/src/util/error.cpp"
# A target is rebuilt only when a source, or the library it links, is newer
# than it (each build takes minutes): a long run in pieces reuses it.
stale() {
  [ ! -x "$build/$1" ] || [ -n "$(find "$src/src" "$src/fuzz" ${2:+"$2"} -newer "$build/$1" \
    \( -name '*.[ch]pp' -o -name 'liblinkfem.so' \) | head -n 1)" ]
}
if stale fuzz_deck; then
  # shellcheck disable=SC2086
  $cxx $flags -o "$build/fuzz_deck" "$src/fuzz/fuzz_deck.cpp" "$src"/src/deck/*.cpp $util
fi
if stale fuzz_packing; then
  # shellcheck disable=SC2086
  $cxx $flags -o "$build/fuzz_packing" "$src/fuzz/fuzz_packing.cpp" "$src/src/packing/packing_io.cpp" \
    "$src/src/packing/packing.cpp" "$src/src/util/bounded_read.cpp" $util
fi
lib=${LINKFEM_BUILD:-$src/build}
case " $targets " in *" checkpoint "*) if stale fuzz_checkpoint "$lib"; then
  # The library's Eigen types are laid out for its -march=native (LINKFEM_NATIVE,
  # the default): the target must see the same alignment.
  native=$(grep -q "LINKFEM_NATIVE:BOOL=OFF" "$lib/CMakeCache.txt" 2>/dev/null || echo -march=native)
  # shellcheck disable=SC2086
  $cxx $flags $native -DLINKFEM_VERSION='"fuzz"' -I"$src" $(pkg-config --cflags PETSc hdf5-openmpi ompi-cxx) \
    -o "$build/fuzz_checkpoint" "$src/fuzz/fuzz_checkpoint.cpp" "$src/src/analysis/quasistatic_checkpoint.cpp" \
    -L"$lib" -Wl,-rpath,"$lib" -llinkfem $(pkg-config --libs PETSc hdf5-openmpi ompi-cxx)
  fi ;;
esac

status=0
for target in $targets; do
  corpus="$build/corpus_$target"
  mkdir -p "$corpus"
  case $target in
    deck) seeds="$src/tests/bad_inputs/decks $src/inputs" ;;
    packing) seeds="$src/tests/bad_inputs/packings $src/tests/data" ;;
    # The target damages its own checkpoint; these seed each of its four modes.
    checkpoint) seeds="$build/seeds_checkpoint"; mkdir -p "$seeds"
      for m in 0 1 2 3; do printf "\\$(printf %o $m)\\377\\377\\0\\0" > "$seeds/mode$m"; done ;;
  esac
  echo "fuzz_$target: ${seconds} s"
  # shellcheck disable=SC2086
  # Open MPI and hwloc keep memory until exit (as in scripts/sanitize.sh): no leak check there.
  leaks=$([ $target = checkpoint ] && echo detect_leaks=0 || echo detect_leaks=1)
  ASAN_OPTIONS=${ASAN_OPTIONS:-$leaks} LINKFEM_FUZZ_SEEDS="$build/seeds_checkpoint" "$build/fuzz_$target" -max_total_time="$seconds" -max_len=$([ $target = checkpoint ] && echo 262144 || echo 8192) -timeout=10 -rss_limit_mb=2048 \
    $([ -f "$src/fuzz/$target.dict" ] && echo "-dict=$src/fuzz/$target.dict") -print_final_stats=1 -artifact_prefix="$build/crash-$target-" \
    "$corpus" $seeds > "$build/fuzz_$target.log" 2>&1 || status=1
  grep -E "DONE|stat::number_of_executed_units|stat::peak_rss_mb|Done [0-9]+ runs|ERROR|SUMMARY" \
    "$build/fuzz_$target.log" || true
done
exit $status
