#!/usr/bin/env bash
# The quick start: installs the Debian packages, builds, and runs the default scene
# (wind waves in a small basin, drawn in the water style) on the CPU backend into out/default/.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install-deps.sh
tools/build.sh
./build/dfpbf run scenes/default.json --out out/default
