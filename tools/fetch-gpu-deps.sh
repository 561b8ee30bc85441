#!/usr/bin/env bash
# Downloads (does not install) the Debian packages the GPU machine needs to build dfpbf into
# .deps/debs/ (git-ignored), to be carried there; tools/gpu-check.sh unpacks them.
set -euo pipefail
cd "$(dirname "$0")/.."
mkdir -p .deps/debs /tmp/amd64/partial
o='-oAPT::Architecture=amd64 -oAPT::Architectures=amd64 -oDir::State::Lists=/tmp/amd64'
apt-get $o update -qq
(cd .deps/debs && apt-get $o download libglm-dev nlohmann-json3-dev libcli11-dev libgtest-dev googletest)
