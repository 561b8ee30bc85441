#!/usr/bin/env bash
# Table 1 (PBF, DFPBF, rDFPBF iterations on the 34.8k dam break at eta = 0.01 % and 0.001 %, with
# the fixed dt = 0.005 s and with the CFL step) and
# Table 2 (the density solver's time a step of PBF, RPBF and rDFPBF on the four dam breaks at
# 0.01 %) of the paper, from whole 3 s runs of the shipped scenes at dt = 0.005 s, then the tables
# as markdown (tools/paper-tables.py).
#   tools/paper-tables.sh [--backend cpu|cuda] [--bin PATH] [--out DIR] [--steps N]
# --steps N shortens every run to N steps (a quick look; the tables are of whole runs).
set -uo pipefail
cd "$(dirname "$0")/.."
backend=cpu bin=build/dfpbf out=bench/out/paper-tables steps=""
# Each option sets the variable of its name: --bin PATH sets bin.
while [ $# -gt 0 ]; do
  case "$1" in
    --backend | --bin | --out | --steps) printf -v "${1#--}" '%s' "$2"; shift 2 ;;
    *) echo "paper-tables: unknown option '$1' (--backend, --bin, --out, --steps)" >&2; exit 2 ;;
  esac
done
[ -x "$bin" ] || { echo "paper-tables: $bin is not built (tools/build.sh)" >&2; exit 2; }
mkdir -p "$out"
length=()
[ -z "$steps" ] || length=(--steps "$steps")
run() {  # name scene args...
  local name=$1 scene=$2; shift 2
  "$bin" run "scenes/$scene.json" --backend "$backend" --no-frames --quiet --out "$out/$name" "${length[@]}" "$@" \
    >"$out/$name.log" 2>&1 || echo "paper-tables: $name failed: $(tail -2 "$out/$name.log" | tr '\n' ' ')" >&2
}
for eta in 1e-4 1e-5; do
  for m in pbf dfpbf rdfpbf; do
    run "table1-$m-$eta" dam_break_35k --method $m --set solver.density_error=$eta
    # The paper's default step is adaptive (its section 4: "unless otherwise stated"), and Table 1
    # states none: the same runs with the CFL step, dt = 0.005 s its upper clamp.
    run "table1cfl-$m-$eta" dam_break_35k --method $m --set solver.density_error=$eta --set time.mode=cfl
  done
done
for s in 19k 35k 58k 73k; do
  for m in pbf rpbf rdfpbf; do run "table2-$m-$s" "dam_break_$s" --method $m; done
done
python3 tools/paper-tables.py "$out"
