#!/usr/bin/env bash
# Times the renderer's whole frame path (particles into the GL buffer, draw, read-back, PNG on
# the worker threads) through `dfpbf bench --render`, at 1920x1080 unless told otherwise, on
#   default  scenes/default.json, 20 steps in (the quick start's wind basin, 5,605 particles; before
#            b1bd15c the 8,664-particle dam break that is now scenes/small_dam_break.json)
#   1m       a synthetic 1M-particle set: the 73.4k dam break's box and block at r = 0.010638298 (just above 1/94)
#            (about 1.0M fluid particles in their initial lattice), no steps (--render-only)
# each also as CASE-water, the same in the water style (--style water; docs/rendering.md), and as
# CASE-water-sprites, the water style with its sphere passes as point sprites instead of the
# compute splat (--set render.water_splat=sprites),
# and writes one CSV row a case to $OUT/bench-render.csv (logs and the bench CSVs beside it):
#   case,renderer,backend,particles,width,height,frames,median_attributes_ms,median_render_ms,
#   median_readback_ms,median_png_ms,frame_path_ms,frames_per_s,commit
# render_ms is the GPU time of the draw (GL timer query); frames_per_s is the whole path,
# pipelined (PNGs on the workers), from the first timed frame to the last PNG written.
#
#   tools/bench-render.sh [--build DIR] [--backend auto|cpu|cuda] [--width W] [--height H]
#                         [--frames N] [CASE ...]   (cases: default 1m default-water 1m-water
#                         default-water-sprites 1m-water-sprites; default: all)
# OUT (environment) names the output folder; default bench/out/render.
set -euo pipefail
cd "$(dirname "$0")/.."
build=build backend=auto width=1920 height=1080 frames=30 cases=()
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build=$2; shift 2 ;;
    --backend) backend=$2; shift 2 ;;
    --width) width=$2; shift 2 ;;
    --height) height=$2; shift 2 ;;
    --frames) frames=$2; shift 2 ;;
    -h|--help) sed -n '2,22p' "$0"; exit 0 ;;
    -*) echo "bench-render.sh: unknown option $1 (see --help)" >&2; exit 2 ;;
    *) cases+=("$1"); shift ;;
  esac
done
[ ${#cases[@]} -gt 0 ] || cases=(default 1m default-water 1m-water default-water-sprites 1m-water-sprites)
bin=$build/dfpbf
[ -x "$bin" ] || { echo "bench-render.sh: no $bin (build first: tools/build.sh)" >&2; exit 2; }
out=${OUT:-bench/out/render}
mkdir -p "$out"
# DFPBF_COMMIT names the commit where the tree has no usable git (the GPU machine's copy).
commit=${DFPBF_COMMIT:-$(git rev-parse --short HEAD 2>/dev/null || echo unknown)}
csv=$out/bench-render.csv
echo "case,renderer,backend,particles,width,height,frames,median_attributes_ms,median_render_ms,median_readback_ms,median_png_ms,frame_path_ms,frames_per_s,commit" >"$csv"

for c in "${cases[@]}"; do
  style=particles splat=()
  base=${c%-sprites}
  [ "$base" = "$c" ] || splat=(--set render.water_splat=sprites)
  case "$base" in *-water) style=water ;; *) [ ${#splat[@]} -eq 0 ] || base=bad ;; esac
  case "${base%-water}" in
    default) args=(scenes/default.json --render --steps 20 --warmup 0) ;;
    1m) args=(scenes/dam_break_73k.json --render-only --set particle_radius=0.010638298) ;;
    *) echo "bench-render.sh: unknown case '$c' (default, 1m, default-water, 1m-water, default-water-sprites," \
         "1m-water-sprites)" >&2; exit 2 ;;
  esac
  args+=(--style "$style" "${splat[@]}")
  log=$out/bench-render-$c.log
  if ! "$bin" bench "${args[@]}" --backend "$backend" --frames "$frames" --width "$width" --height "$height" \
       --csv "$out/bench-render-$c-phases.csv" --frames-dir "$out/frames-$c" >"$log" 2>&1; then
    echo "bench-render.sh: case $c failed; the end of $log:" >&2
    tail -5 "$log" >&2
    exit 1
  fi
  python3 - "$c" "$out/bench-render-$c-phases.csv" "$log" "$width" "$height" "$frames" "$commit" >>"$csv" <<'PY'
import csv, re, sys
case, phases, log, width, height, frames, commit = sys.argv[1:]
rows = {r["phase"]: r for r in csv.DictReader(open(phases))}
text = open(log).read()
renderer = re.search(r"^renderer: (.*)$", text, re.M)
renderer = renderer.group(1).split(" (")[0] if renderer else "unknown"
any_row = next(iter(rows.values()))
m = lambda k: float(rows[k]["median_ms"])
print(",".join([case, renderer.replace(",", ";"), any_row["backend"], any_row["fluid_particles"], width, height, frames,
                f"{m('render_attributes'):.3f}", f"{m('render_draw'):.3f}", f"{m('render_readback'):.3f}",
                f"{m('render_png'):.2f}", f"{m('render_frame_path'):.2f}", f"{m('render_frames_per_s'):.2f}", commit]))
PY
  # The frames were only for timing: keep the last one to look at, and the logs and CSVs.
  last=$(ls "$out/frames-$c"/frame_*.png | tail -1)
  cp "$last" "$out/bench-render-$c-frame.png"
  rm -rf "$out/frames-$c"
done
column -s, -t <"$csv" 2>/dev/null || cat "$csv"
echo "wrote $csv"
