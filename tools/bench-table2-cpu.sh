#!/usr/bin/env bash
# The paper's Table 2 on the CPU backend: the four dam breaks with rDFPBF at eta = 0.01 %,
# fixed dt = 0.005 s, timed over the first STEPS steps (default 400, i.e. 2 s of the collapse).
# Writes bench/out/table2-cpu-<scene>.csv and prints the table last.
set -euo pipefail
cd "$(dirname "$0")/.."
steps=${STEPS:-400}
bin=build/dfpbf
[ -x "$bin" ] || tools/build.sh
mkdir -p bench/out
for s in 19k 35k 58k 73k; do
  "$bin" bench "scenes/dam_break_$s.json" --backend cpu --steps "$steps" --warmup 0 \
    --csv "bench/out/table2-cpu-$s.csv" | tee "bench/out/table2-cpu-$s.log"
done
echo
echo "scene  fluid  median_step_ms  mean_step_ms  median_density_ms  mean_density_ms  mean_density_iterations"
for s in 19k 35k 58k 73k; do
  awk -F, -v s="$s" '
    $7=="total" {fluid=$4; mt=$8; at=$9; it=$10}
    $7=="density" {md=$8; ad=$9}
    END {printf "%-6s %6d %15.1f %13.1f %18.1f %16.1f %24.2f\n", s, fluid, mt, at, md, ad, it}' \
    "bench/out/table2-cpu-$s.csv"
done
