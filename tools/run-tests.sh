#!/usr/bin/env bash
# Builds (if needed) and runs the whole test suite with CTest. GPU tests report skipped where
# there is no GPU.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/build.sh
cd build
ctest --output-on-failure -j"$(nproc)"
