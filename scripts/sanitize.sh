#!/bin/sh
# Build LinkFEM with AddressSanitizer and UndefinedBehaviorSanitizer
# (the CMake option LINKFEM_SANITIZE) and run the test suite under them.
#
#   scripts/sanitize.sh                 unit tests and the bad-input catalogue
#   scripts/sanitize.sh -L regression   any ctest selection instead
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

cmake -S "$src" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DLINKFEM_SANITIZE=ON -DLINKFEM_NATIVE=OFF
cmake --build "$build" -j "$jobs"

export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=0:abort_on_error=1:strict_string_checks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1:exitcode=99}"
if [ $# -eq 0 ]; then set -- -L "unit|bad_input"; fi
cd "$build"
ctest --output-on-failure -j "$jobs" "$@"
