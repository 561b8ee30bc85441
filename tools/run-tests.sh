#!/usr/bin/env bash
# Builds (if needed) and runs the whole test suite with CTest. GPU tests report skipped where
# there is no GPU.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/build.sh
# Two OpenMP threads a test and half as many test processes as cores: OpenMP threads that
# outnumber the cores spin against each other, and the solver tests then take minutes.
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-2}
jobs=$(( $(nproc) / OMP_NUM_THREADS ))
[ "$jobs" -ge 1 ] || jobs=1
cd build
ctest --output-on-failure -j"$jobs"
