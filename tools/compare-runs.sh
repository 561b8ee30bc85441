#!/usr/bin/env bash
# Behaviour unchanged? Runs the same scenes with two dfpbf binaries (an older build and this
# one) and compares what the physics decides: every metrics.csv column but the timings (ms_*),
# and the final particle state (a VTK file of the last step), which must be the same bits.
#   tools/compare-runs.sh OLD_BINARY NEW_BINARY [--backend cpu|cuda] [--steps N] [--out DIR]
# Scenes: the small dam break (the quick start's scene before b1bd15c), the paper's 19k dam
# break with PBF, RPBF, DFPBF, rDFPBF and pbf_equality, a warm-started run, a wind scene, and the
# two stress scenes. Exit 1 when any
# differs; one line a case either way.
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -ge 2 ] || { echo "usage: tools/compare-runs.sh OLD_BINARY NEW_BINARY [--backend B] [--steps N] [--out DIR]" >&2; exit 2; }
old=$1 new=$2
shift 2
backend=cpu steps=20 out=out/compare-runs
while [ $# -gt 0 ]; do
  case $1 in
    --backend) backend=$2; shift 2 ;;
    --steps) steps=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    *) echo "compare-runs: unknown option $1" >&2; exit 2 ;;
  esac
done
for b in "$old" "$new"; do [ -x "$b" ] || { echo "compare-runs: $b is not an executable" >&2; exit 2; }; done

cases=(
  "small-dam-break|scenes/small_dam_break.json|"
  "dam19k-rdfpbf|scenes/dam_break_19k.json|"
  "dam19k-dfpbf|scenes/dam_break_19k.json|--method dfpbf"
  "dam19k-pbf|scenes/dam_break_19k.json|--method pbf"
  "dam19k-rpbf|scenes/dam_break_19k.json|--method rpbf"
  "dam19k-pbf_equality|scenes/dam_break_19k.json|--method pbf_equality"
  "dam19k-warm|scenes/dam_break_19k.json|--set solver.warm_start=0.5"
  "wind-x18|scenes/wind_block_x18_z05.json|"
  "stress-corner|scenes/stress/off_lattice_corner.json|"
  "stress-thrown|scenes/stress/blocks_thrown_4ms.json|"
)
# The columns that are not timings, by name, from the header.
physics_columns() { head -1 "$1" | tr ',' '\n' | grep -n -v '^ms_' | cut -d: -f1 | paste -sd, -; }

failed=0
for c in "${cases[@]}"; do
  IFS='|' read -r name scene extra <<< "$c"
  for side in old new; do
    bin=$old; [ $side = new ] && bin=$new
    # shellcheck disable=SC2086
    "$bin" run "$scene" --backend "$backend" --steps "$steps" --no-frames --quiet --vtk-every "$steps" \
      --out "$out/$name-$side" $extra > "$out-$name-$side.log" 2>&1 || { echo "$name: $side run failed (see $out-$name-$side.log)"; failed=1; continue 2; }
  done
  cols=$(physics_columns "$out/$name-old/metrics.csv")
  if ! cmp -s <(cut -d, -f"$cols" "$out/$name-old/metrics.csv") <(cut -d, -f"$cols" "$out/$name-new/metrics.csv"); then
    echo "$name: metrics differ"; failed=1; continue
  fi
  vo=$(ls "$out/$name-old/vtk/"*.vtk 2>/dev/null | tail -1) vn=$(ls "$out/$name-new/vtk/"*.vtk 2>/dev/null | tail -1)
  if [ -z "$vo" ] || ! cmp -s "$vo" "$vn"; then echo "$name: final state differs"; failed=1; continue; fi
  echo "$name: same ($steps steps, $(($(wc -l < "$out/$name-new/metrics.csv") - 1)) metrics rows, final state bit-identical)"
done
exit $failed
