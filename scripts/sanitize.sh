#!/bin/sh
# Build LinkFEM with AddressSanitizer and UndefinedBehaviorSanitizer
# (the CMake option LINKFEM_SANITIZE) and run the test suite under them.
#
#   scripts/sanitize.sh                 the whole ctest suite (unit, bad inputs,
#                                       regression, MPI)
#   scripts/sanitize.sh -L unit         any ctest selection instead
#
# Build folder: $LINKFEM_SANITIZE_BUILD (default build-sanitize/), jobs: $JOBS
# (default 2). Not part of `make test`: the instrumented build is slow.
#
# Leak detection is off: Open MPI and PETSc keep allocations until exit that
# LeakSanitizer reports as leaks of ours. Any ASan error or UBSan report stops
# the test that hit it (halt_on_error), so ctest counts it as failed; UBSan
# exits with 99 so that a report is never mistaken for linkfem's input-error
# status 1 by the bad-input cases.
set -eu
src=$(cd "$(dirname "$0")/.." && pwd)
build=${LINKFEM_SANITIZE_BUILD:-$src/build-sanitize}
jobs=${JOBS:-2}

# Set before the build too: listing a GoogleTest executable's cases (at
# build time) runs it, and LeakSanitizer would fail that on MPI's allocations.
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=0:abort_on_error=1:strict_string_checks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1:exitcode=99}"

cmake -S "$src" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DLINKFEM_SANITIZE=ON -DLINKFEM_NATIVE=OFF
cmake --build "$build" -j "$jobs"

# The instrumented code runs a few times slower: the TIMEOUT of every test is
# multiplied by $TIMEOUT_SCALE (default 4) in this build folder only (the
# generated CTestTestfile.cmake files; a reconfigure writes them afresh).
scale=${TIMEOUT_SCALE:-4}
find "$build/tests" -name CTestTestfile.cmake | while read -r f; do
  grep -q linkfem_timeout_scaled "$f" && continue
  perl -pi -e 's/TIMEOUT "(\d+)"/"TIMEOUT \"" . ($1 * '"$scale"') . "\""/ge' "$f"
  echo "# linkfem_timeout_scaled x$scale" >> "$f"
done
cd "$build"
ctest --output-on-failure -j "$jobs" "$@"
