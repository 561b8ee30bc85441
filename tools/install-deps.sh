#!/usr/bin/env bash
# Installs the Debian 12 packages dfpbf builds with. Safe to run again.
# The CUDA toolkit is optional and not installed here: the CPU build needs none.
# The renderer needs no GPU: Mesa's llvmpipe (libegl-mesa0, libgl1-mesa-dri) through EGL. ffmpeg makes DIR/video.mp4 (a run without it still writes the frames).
set -euo pipefail
packages=(
  build-essential cmake pkg-config
  libglm-dev nlohmann-json3-dev libcli11-dev libgtest-dev libstb-dev libtinyobjloader-dev
  python3 python3-glad python3-matplotlib
  libegl-dev libgl-dev libegl-mesa0 libgl1-mesa-dri libglvnd0
  ffmpeg
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all packages present"
  exit 0
fi
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
echo "install-deps: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
