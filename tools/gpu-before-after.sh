#!/usr/bin/env bash
# On the GPU machine, after `tools/gpu-check.sh build`: builds an older source tree of dfpbf
# (BASE_SRC, e.g. `git archive <commit> | tar -x -C build-base-src`, carried along) with CUDA,
# checks that this build's CUDA runs are the same as the older one's (tools/compare-runs.sh
# --backend cuda: every metrics column but the timings and the final state, bit for bit), and
# times both on the same card, alternating old and new, for the bench table.
#   tools/gpu-before-after.sh BASE_SRC [LABEL]
# Lines go to stdout and to SUMMARY_FILE (if set); logs and CSVs to $OUT/before-after.
set -uo pipefail
cd "$(dirname "$0")/.."
[ $# -ge 1 ] || { echo "usage: tools/gpu-before-after.sh BASE_SRC [LABEL]" >&2; exit 2; }
base_src=$1 label=${2:-base}
OUT=${OUT:-/tmp/dfpbf-gpu-out}
dir=$OUT/before-after
mkdir -p "$dir"
note() { echo "== $1"; [ -z "${SUMMARY_FILE:-}" ] || echo "$1" >>"$SUMMARY_FILE"; }
export PATH="/usr/local/cuda/bin:$PATH"
new=build-gpu/dfpbf old=build-gpu-base/dfpbf
[ -x "$new" ] || { echo "gpu-before-after: $new is missing: run tools/gpu-check.sh build first" >&2; exit 2; }
[ -f "$base_src/CMakeLists.txt" ] || { echo "gpu-before-after: $base_src is not a dfpbf source tree" >&2; exit 2; }

# The carried packages (GLM, nlohmann-json, CLI11), unpacked as tools/gpu-check.sh does.
mkdir -p .deps/root
for f in .deps/debs/*.deb; do dpkg -x "$f" .deps/root; done
t0=$(date +%s)
if cmake -S "$base_src" -B build-gpu-base -DCMAKE_BUILD_TYPE=Release -DDFPBF_CUDA=ON -DCMAKE_CUDA_ARCHITECTURES=90 \
     -DDFPBF_BUILD_TESTS=OFF -DDFPBF_RENDER=OFF -DCMAKE_PREFIX_PATH="$PWD/.deps/root/usr" >"$dir/configure.log" 2>&1 &&
   cmake --build build-gpu-base -j"$(nproc)" --target dfpbf >"$dir/build.log" 2>&1; then
  note "before-after: $label built ($(( $(date +%s) - t0 )) s)"
else
  note "before-after: $label build FAILED"; tail -20 "$dir/build.log"; exit 1
fi

if tools/compare-runs.sh "$old" "$new" --backend cuda --steps 40 --out "$dir/runs" >"$dir/compare-runs.log" 2>&1; then
  note "before-after: cuda runs the same as $label ($(grep -c ': same' "$dir/compare-runs.log") cases, 40 steps)"
else
  note "before-after: cuda runs DIFFER from $label: $(grep -v ': same' "$dir/compare-runs.log" | tr '\n' ';')"
fi

# Alternating old and new, twice each, so that a drift of the card's clocks shows as noise in
# both, not as a difference between them.
bench() {  # tag binary scene steps warmup [--set ...]
  local tag=$1 bin=$2 scene=$3 steps=$4 warmup=$5; shift 5
  "$bin" bench "$scene" --backend cuda --steps "$steps" --warmup "$warmup" --csv "$dir/$tag.csv" "$@" \
    >"$dir/$tag.log" 2>&1 && note "$(python3 tools/bench-table.py --summary-line "$tag" "$dir/$tag.csv")" ||
    note "$tag: FAILED ($(tail -2 "$dir/$tag.log" | tr '\n' ' '))"
}
for round in 1 2; do
  for side in old new; do
    bin=$old; [ $side = new ] && bin=$new
    bench "$side-$round-19k" "$bin" scenes/dam_break_19k.json 200 20
    bench "$side-$round-73k" "$bin" scenes/dam_break_73k.json 200 20
    bench "$side-$round-1m" "$bin" scenes/dam_break_73k.json 50 10 --set particle_radius=0.010638298
  done
done
