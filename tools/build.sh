#!/usr/bin/env bash
# Configures and builds dfpbf into build/ (Release). CUDA parts are compiled when nvcc is found
# (on PATH or in /usr/local/cuda/bin); pass -DDFPBF_CUDA=OFF to leave them out.
set -euo pipefail
cd "$(dirname "$0")/.."
if ! command -v nvcc >/dev/null 2>&1 && [ -x /usr/local/cuda/bin/nvcc ]; then
  export PATH="/usr/local/cuda/bin:$PATH"
fi
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "$@"
cmake --build build -j"$(nproc)"
