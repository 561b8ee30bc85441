#!/usr/bin/env bash
# On the GPU machine: unpack the carried packages, build with CUDA, run the whole test suite
# (GPU tests on), compare the GPU engine with the reference, run compute-sanitizer, and time
# the Table 2 dam breaks and scaled ones, and check and time the renderer. Prints a summary
# table last; logs go to $OUT.
#   tools/gpu-check.sh [STAGE ...]   stages: build test gputest video compare sanitize bench lanes grid warm scale1m scale scale10m wind1m render random tables stress wind1m15s tall10m bodies reproduce chebyshev paper1m coarse
#   (default: build test compare sanitize bench scale1m; gputest runs only the GPU tests
#   (GPU_TEST_REPEAT=N runs them N times, each with fresh random inputs), video the video tests
#   (their outcome depends on the machine's ffmpeg and OpenCV), lanes
#   times 73k and 1M with 1-16 threads a particle, grid the tall column at 73.4k and 1M kernel by
#   kernel (DFPBF_CUDA_KERNEL_TIMES=1), then its grid phase with 1 and 8, scale times 282k, 1M and 4M, scale10m
#   the 9.8M at dt 0.005 s (steps 11-50) and 0.0025 s, wind1m times
#   the 1M dam break with the wind blowing every step; render builds if needed, then checks the
#   EGL device and CUDA-GL sharing (the RenderInterop tests, compute-sanitizer on a CUDA run with
#   frames) and runs tools/bench-render.sh into $OUT/render: tools/gpu-check.sh render;
#   random runs the randomized scenes of tests/test_random_scenes.cpp on the CUDA backend at
#   20k-200k particles (RANDOM_SCENES=N of them, default 40); tables the paper's Tables 1 and 2
#   (tools/paper-tables.sh) into $OUT/tables; stress the scenes that used to explode (issue 15):
#   scenes/stress/*, the thrown blocks with 1-8 threads a particle and the non-deterministic sort;
#   wind1m15s the 1M wind block for its 15 s; tall10m the 9.8M tall dam break past its old
#   blow-up at step 53; bodies the rigid bodies of issue 17: their GPU tests, the shipped body
#   scenes checked for fluid inside the bodies, compute-sanitizer on the lifebuoy, the cost of a
#   dynamic body (lifebuoy dynamic against the same scene with it static, interleaved) and the
#   body scenes' step rates, and a short lifebuoy run with frames; reproduce the paper's tables
#   and figures in full mode (tools/reproduce.py --backend cuda) into $OUT/reproduce, only the
#   frames its figures show kept; the plots need matplotlib, which the GPU machine lacks: fetch
#   $OUT/reproduce and run tools/reproduce.py --report-only --out DIR where it is; chebyshev
#   issue 19's table: the tall benchmark column at 73.4k-4M particles, plain and accelerated
#   (Chebyshev, with the warm start, and after five plain iterations: solver_args); paper1m the
#   same solvers on the paper's (corrected) dam break and Figure 9's wind block at 1.0M
#   particles; coarse the coarse correction on the chebyshev stage's columns (solver_args);
#   REPRODUCE_PARTS=table1,table2 limits the reproduce stage to those parts)
# Needs: .deps/debs/*.deb and .gl/*.deb, carried (tools/fetch-gpu-deps.sh fetches them where the
# registry is reachable): run(carry=[".deps", ".gl"]).
set -uo pipefail
cd "$(dirname "$0")/.."
OUT=${OUT:-/tmp/dfpbf-gpu-out}
mkdir -p "$OUT"
stages=("$@")
[ ${#stages[@]} -gt 0 ] || stages=(build test compare sanitize bench scale1m)
in_list() { local x=$1 s; shift; for s in "$@"; do [ "$s" = "$x" ] && return 0; done; return 1; }
has() { in_list "$1" "${stages[@]}"; }
# A misspelt stage would otherwise do nothing and still print a summary, so refuse it.
known=(build test gputest video compare sanitize bench lanes grid warm scale1m scale scale10m wind1m render random tables stress wind1m15s tall10m bodies reproduce chebyshev paper1m coarse)
for s in "${stages[@]}"; do
  if ! in_list "$s" "${known[@]}"; then
    echo "gpu-check: unknown stage '$s' (stages: ${known[*]})" >&2
    exit 2
  fi
done
if ! [[ "${GPU_TEST_REPEAT:-1}" =~ ^[1-9][0-9]*$ ]]; then
  echo "gpu-check: GPU_TEST_REPEAT must be a whole number of runs, 1 or more (got '$GPU_TEST_REPEAT')" >&2
  exit 2
fi
summary=()
# SUMMARY_FILE (optional) gets each line as it comes, so a run cut short keeps what it measured.
note() { summary+=("$1"); echo "== $1"; [ -z "${SUMMARY_FILE:-}" ] || echo "$1" >>"$SUMMARY_FILE"; }
export PATH="/usr/local/cuda/bin:$PATH"
BUILD=build-gpu
BIN=$BUILD/dfpbf

# The carried GLAD generator (python3-glad) and its Python modules, for the renderer.
export PATH="$PWD/.deps/root/usr/bin:$PATH"
export PYTHONPATH="$PWD/.deps/root/usr/lib/python3/dist-packages${PYTHONPATH:+:$PYTHONPATH}"

build_stage() {
  mkdir -p .deps/root
  for f in .deps/debs/*.deb; do dpkg -x "$f" .deps/root; done
  # The GL/EGL loader libraries the NVIDIA EGL driver needs (../shared/GPU-MACHINE.md).
  if ls .gl/*.deb >/dev/null 2>&1; then
    for f in .gl/*.deb; do dpkg -x "$f" /; done
    ldconfig
  fi
  t0=$(date +%s)
  if cmake -S . -B $BUILD -DCMAKE_BUILD_TYPE=Release -DDFPBF_CUDA=ON -DCMAKE_CUDA_ARCHITECTURES=90 \
       -DCMAKE_PREFIX_PATH="$PWD/.deps/root/usr" >"$OUT/configure.log" 2>&1 &&
     cmake --build $BUILD -j"$(nproc)" >"$OUT/build.log" 2>&1; then
    note "build: ok ($(( $(date +%s) - t0 )) s)"
  else
    note "build: FAILED (see build.log)"; tail -40 "$OUT/configure.log" "$OUT/build.log"; printf '%s\n' "${summary[@]}"; exit 1
  fi
  nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv,noheader | sed 's/^/gpu: /'
  $BIN info | tee "$OUT/info.log"
}
if has build || { has render && [ ! -x $BIN ]; }; then build_stage; fi
# Every other stage runs the CUDA build: without one it would log "no such file" per command.
if [ ! -x $BIN ]; then
  echo "gpu-check: $BIN is missing: add the build stage (tools/gpu-check.sh build ${stages[*]})" >&2
  exit 2
fi

if has test; then
  # Eight test processes with 2 OpenMP threads each: with 16 threads each, the CPU tests spin
  # against each other and take minutes (seen on the H100 host: 540 s for one test).
  (cd $BUILD && OMP_NUM_THREADS=2 timeout 300 ctest --output-on-failure -j8 >"$OUT/ctest.log" 2>&1)
  note "tests: $(grep -E 'tests passed' "$OUT/ctest.log" || echo 'no summary')"
  grep -E '\(Skipped\)|\(Failed\)' "$OUT/ctest.log" | sed 's/^/   /' | head -20
  (cd $BUILD && ./tests/dfpbf_tests --gtest_filter='Cuda*' --gtest_repeat="${GPU_TEST_REPEAT:-1}" >"$OUT/gpu-tests.log" 2>&1)
  note "gpu tests: $(grep -E '^\[  (PASSED|FAILED|SKIPPED) ' "$OUT/gpu-tests.log" | tr '\n' ' ')"
fi

if has gputest && ! has test; then
  (cd $BUILD && ./tests/dfpbf_tests --gtest_filter='Cuda*' --gtest_repeat="${GPU_TEST_REPEAT:-1}" >"$OUT/gpu-tests.log" 2>&1)
  note "gpu tests: $(grep -E '^\[  (PASSED|FAILED|SKIPPED) ' "$OUT/gpu-tests.log" | tr '\n' ' ')"
  grep -E '^\[  FAILED|Failure' -A3 "$OUT/gpu-tests.log" | head -30
fi

if has video; then
  # The tests of dfpbf run's video and tools/make-video.py: which branch they check depends on
  # whether the machine has ffmpeg and an OpenCV that writes MP4 (the GPU machine has no ffmpeg;
  # its Python, /opt/torch/.venv, has OpenCV 5.0.0, which does).
  (cd $BUILD && timeout 120 ctest -R '^(VideoCli|MakeVideoScript)\.' --output-on-failure >"$OUT/video-tests.log" 2>&1)
  note "video tests: $(grep -E 'tests passed' "$OUT/video-tests.log" || echo 'no summary')"
  grep -E '\(Skipped\)|\(Failed\)' "$OUT/video-tests.log" | sed 's/^/   /'
fi

if has compare; then
  for s in dam_break_19k default; do
    $BIN compare scenes/$s.json --backend cuda --steps 20 >"$OUT/compare-$s.log" 2>&1
    note "compare $s (cuda vs reference, 20 steps): $(tail -1 "$OUT/compare-$s.log")"
  done
  $BIN compare scenes/dam_break_19k.json --method dfsph --backend cuda --steps 20 >"$OUT/compare-dfsph-19k.log" 2>&1
  note "compare dam_break_19k dfsph (cuda vs reference, 20 steps): $(tail -1 "$OUT/compare-dfsph-19k.log")"
fi

# The small rdfpbf dam break the compute-sanitizer runs use: tiny_scene NAME STEPS [MORE] writes
# it to stdout, named NAME, STEPS steps long, MORE (', "key": value') added after "time".
tiny_scene() {
  cat <<JSON
{"name": "$1", "particle_radius": 0.025, "container": {"min": [0,0,0], "max": [0.6,0.3,0.4]},
 "fluid_blocks": [{"min": [0,0,0], "max": [0.25,0.3,0.3]}],
 "solver": {"method": "rdfpbf", "omega": "default", "density_error": 1e-4, "divergence_error": 1e-3,
   "min_density_iterations": 1, "max_density_iterations": 100, "min_velocity_iterations": 1,
   "max_velocity_iterations": 100, "epsilon": "default", "kernel": "cubic", "viscosity": 1e-3,
   "scorr_k": 0, "scorr_n": 4, "scorr_dq": 0.2},
 "time": {"mode": "fixed", "dt": 0.005, "steps": $2}${3:-}}
JSON
}

if has sanitize; then
  tiny_scene tiny 5 >"$OUT/tiny.json"
  for tool in memcheck racecheck; do
    compute-sanitizer --tool $tool --error-exitcode 9 $BIN run "$OUT/tiny.json" --backend cuda --quiet \
      --out "$OUT/san-$tool" >"$OUT/sanitizer-$tool.log" 2>&1
    note "compute-sanitizer $tool: exit $? ($(grep -E 'ERROR SUMMARY|RACECHECK SUMMARY' "$OUT/sanitizer-$tool.log" | head -1))"
  done
fi

# The --set arguments of one density solver of the chebyshev and paper1m stages, into `extra`:
# none, chebyshev, warm (Chebyshev with the warm start), delay5 (Chebyshev after five plain
# iterations, not two: on the CPU it removed the energy gain of 7 of 100 random scenes at step 1
# and took a third fewer iterations at 1M, bench/RESULTS.md; measured here before it can be the
# default).
solver_args() {
  case $1 in
    warm) extra=(--set solver.acceleration=chebyshev --set solver.warm_start=0.5) ;;
    delay5) extra=(--set solver.acceleration=chebyshev --set solver.chebyshev_delay=5) ;;
    coarse) extra=(--set solver.coarse_correction=true) ;;
    *) extra=(--set solver.acceleration=$1) ;;
  esac
}

bench_line() {  # scene-label csv
  python3 tools/bench-table.py --summary-line "$1" "$2"
}

if has bench; then
  for s in 19k 35k 58k 73k; do
    $BIN bench scenes/dam_break_$s.json --backend cuda --steps 200 --warmup 20 --csv "$OUT/bench-cuda-$s.csv" \
      >"$OUT/bench-cuda-$s.log" 2>&1 && note "$(bench_line cuda-$s "$OUT/bench-cuda-$s.csv")"
  done
  # DFSPH beside it (issue 18), on the 34.7k and 73.4k dam breaks.
  for s in 35k 73k; do
    $BIN bench scenes/dam_break_$s.json --method dfsph --backend cuda --steps 200 --warmup 20 \
      --csv "$OUT/bench-cuda-dfsph-$s.csv" >"$OUT/bench-cuda-dfsph-$s.log" 2>&1 &&
      note "$(bench_line cuda-dfsph-$s "$OUT/bench-cuda-dfsph-$s.csv")" ||
      note "dfsph $s: FAILED ($(tail -2 "$OUT/bench-cuda-dfsph-$s.log" | tr '\n' ' '))"
  done
  OMP_NUM_THREADS=$(nproc) $BIN bench scenes/dam_break_73k.json --backend cpu --steps 40 --warmup 5 \
    --csv "$OUT/bench-cpu16-73k.csv" >"$OUT/bench-cpu16-73k.log" 2>&1 &&
    note "$(bench_line cpu$(nproc)-73k "$OUT/bench-cpu16-73k.csv")"
fi

if has wind1m; then
  # Issue 5's speed item: the wind phase at 1M particles, blowing in every step (no pulses), the
  # paper's Figure 9 wind; its share of the step is printed in the summary line.
  wind='{"velocity": [-18, 0, -0.5], "amplitude": 3.0, "beta": 1.5, "seed": 1}'
  $BIN bench scenes/dam_break_73k.json --backend cuda --steps 50 --warmup 10 --set particle_radius=0.010638298 \
    --set "wind=$wind" --csv "$OUT/bench-cuda-wind-1m.csv" >"$OUT/bench-cuda-wind-1m.log" 2>&1 &&
    note "$(bench_line cuda-wind-1m "$OUT/bench-cuda-wind-1m.csv")" ||
    note "wind 1M: FAILED ($(tail -2 "$OUT/bench-cuda-wind-1m.log" | tr '\n' ' '))"
fi

radii=()
# r = 1/(2k): every extent of the block and the box is a whole number of lattice spacings, so the
# lattice keeps one spacing from the walls (282k, 1.0M, 4.0M, 9.8M fluid particles).
# The radii lie just above 1/62, 1/94, 1/148, 1/200: at r = 0.010638 (1/94 cut to six digits,
# below it) the 2 m block is 94.003 spacings, the sampler fits one more layer and the lattice
# starts half a spacing from the floor (that run blew up in its first steps).
has scale1m && radii=(0.010638298)
# The 9.8M (r = 0.005) is scale10m's: it blows up at step 53 of this 60-step window.
has scale && radii=(0.0161290323 0.010638298 0.0067567568)
if [ ${#radii[@]} -gt 0 ]; then
  # The 73.4k dam break with a smaller radius: the same box and block.
  for r in "${radii[@]}"; do
    $BIN bench scenes/dam_break_73k.json --backend cuda --steps 50 --warmup 10 --set particle_radius=$r \
      --csv "$OUT/bench-cuda-r$r.csv" >"$OUT/bench-cuda-r$r.log" 2>&1 &&
      note "$(bench_line cuda-r$r "$OUT/bench-cuda-r$r.csv")" || note "scale r=$r: FAILED ($(tail -2 "$OUT/bench-cuda-r$r.log" | tr '\n' ' '))"
  done
fi

if has chebyshev; then
  # Issue 19: the density solver's iterations and time against particle count, plain and with
  # Chebyshev acceleration, on the tall benchmark column at 73.4k, 282k, 1M and 4M particles
  # (steps 11-60; CHEBYSHEV_10M=1 adds 9.8M); `warm` is Chebyshev with the capped warm start.
  cheb_radii=(0.025 0.0161290323 0.010638298 0.0067567568)
  [ -z "${CHEBYSHEV_10M:-}" ] || cheb_radii+=(0.005)
  for r in "${cheb_radii[@]}"; do
    for a in none chebyshev warm delay5; do
      solver_args $a
      $BIN bench scenes/tall_dam_break_73k.json --backend cuda --steps 50 --warmup 10 --set particle_radius=$r \
        "${extra[@]}" --csv "$OUT/bench-cuda-tall-$a-r$r.csv" >"$OUT/bench-cuda-tall-$a-r$r.log" 2>&1 &&
        note "$(bench_line tall-$a-r$r "$OUT/bench-cuda-tall-$a-r$r.csv")" ||
        note "tall $a r=$r: FAILED ($(tail -2 "$OUT/bench-cuda-tall-$a-r$r.log" | tr '\n' ' '))"
    done
  done
fi

if has coarse; then
  # Issue 19: the coarse correction (docs/physics.md) on the chebyshev stage's columns, 73.4k to
  # 4M (steps 11-60); the chebyshev stage's plain and Chebyshev rows are the comparison.
  for r in 0.025 0.0161290323 0.010638298 0.0067567568; do
    solver_args coarse
    $BIN bench scenes/tall_dam_break_73k.json --backend cuda --steps 50 --warmup 10 --set particle_radius=$r \
      "${extra[@]}" --csv "$OUT/bench-cuda-tall-coarse-r$r.csv" >"$OUT/bench-cuda-tall-coarse-r$r.log" 2>&1 &&
      note "$(bench_line tall-coarse-r$r "$OUT/bench-cuda-tall-coarse-r$r.csv")" ||
      note "tall coarse r=$r: FAILED ($(tail -2 "$OUT/bench-cuda-tall-coarse-r$r.log" | tr '\n' ' '))"
  done
fi

if has scale10m; then
  # The 9.8M dam break alone, in a window that ends before the fixed-step run's blow-up at step 53
  # (seen on an H200; the dam-break front, up to 2 sqrt(g H) = 9 m/s, crosses about 4 particle
  # diameters in a 0.005 s step), and the same scene at half the step (SCALE10M_DT picks them).
  for dt in ${SCALE10M_DT:-0.005 0.0025}; do
    $BIN bench scenes/dam_break_73k.json --backend cuda --steps 40 --warmup 10 --set particle_radius=0.005 \
      --set time.dt=$dt --csv "$OUT/bench-cuda-10m-dt$dt.csv" >"$OUT/bench-cuda-10m-dt$dt.log" 2>&1 &&
      note "$(bench_line cuda-10m-dt$dt "$OUT/bench-cuda-10m-dt$dt.csv")" ||
      note "10M dt=$dt: FAILED ($(tail -2 "$OUT/bench-cuda-10m-dt$dt.log" | tr '\n' ' '))"
  done
fi

if has render; then
  # The GL runtime libraries, where the build stage did not unpack them in this run.
  if ls .gl/*.deb >/dev/null 2>&1 && ! ldconfig -p | grep -q libEGL.so.1; then
    for f in .gl/*.deb; do dpkg -x "$f" /; done
    ldconfig
  fi
  $BIN info >"$OUT/render-info.log" 2>&1
  note "render: $(grep -E '^renderer:' "$OUT/render-info.log")"
  note "render device: $(grep -E 'render device:' "$OUT/render-info.log" | sed 's/^ *render device: //')"
  note "$(grep -E 'CUDA-GL sharing:' "$OUT/render-info.log" | sed 's/^ *//')"
  (cd $BUILD && ./tests/dfpbf_tests --gtest_filter='RenderInterop*:Render*:Overlay*:SceneRender*:VideoCli*:PngQueue*' >"$OUT/render-tests.log" 2>&1)
  note "render tests: $(grep -E '^\[  (PASSED|FAILED|SKIPPED) ' "$OUT/render-tests.log" | tr '\n' ' ')"
  grep -E '^\[  (FAILED|SKIPPED) +\] [A-Za-z]' "$OUT/render-tests.log" | sed 's/^/   /' | head -10
  tiny_scene render-tiny 8 ', "render": {"fps": 200}' >"$OUT/render-tiny.json"
  compute-sanitizer --tool memcheck --error-exitcode 9 $BIN run "$OUT/render-tiny.json" --backend cuda --quiet \
    --width 320 --height 180 --out "$OUT/render-san" >"$OUT/render-sanitizer.log" 2>&1
  note "compute-sanitizer memcheck, CUDA run with frames (CUDA-GL sharing): exit $? ($(grep -E 'ERROR SUMMARY' "$OUT/render-sanitizer.log" | head -1); $(grep -E 'particles to GL' "$OUT/render-sanitizer.log" | sed 's/^ *//'))"
  if OUT="$OUT/render" tools/bench-render.sh --build $BUILD --backend cuda >"$OUT/bench-render.log" 2>&1; then
    note "bench-render (1920x1080, $OUT/render/bench-render.csv):"
    while IFS= read -r line; do note "  $line"; done < <(column -s, -t <"$OUT/render/bench-render.csv" 2>/dev/null || cat "$OUT/render/bench-render.csv")
  else
    note "bench-render: FAILED ($(tail -3 "$OUT/bench-render.log" | tr '\n' ' '))"
  fi
  # Issue 20: where the water style's 1M draw goes, pass by pass (GL timestamps; the waits for
  # them slow this run's frame path a little, so its other figures are not the bench's).
  for splat in compute sprites; do
    rm -rf "$OUT/render/frames-water-passes"
    DFPBF_WATER_PASS_TIMES=1 $BIN bench scenes/dam_break_73k.json --render-only --set particle_radius=0.010638298 \
      --set render.water_splat=$splat --style water --backend cuda --frames 30 --width 1920 --height 1080 \
      --csv "$OUT/render/water-passes-1m-$splat.csv" --frames-dir "$OUT/render/frames-water-passes" \
      >"$OUT/render/water-passes-1m-$splat.log" 2>&1
    note "water passes 1M 1920x1080, $splat: rc $? $(grep -E 'GPU time by pass' "$OUT/render/water-passes-1m-$splat.log")"
  done
  rm -rf "$OUT/render/frames-water-passes"
fi

if has warm; then
  # The warm start (solver.warm_start, docs/physics.md) against the paper's cold start over the
  # same steps, on the tall benchmark column: 73.4k (steps 11-110) and 1M (steps 11-60), the 1M
  # also with the carried multipliers uncapped (solver.warm_start_cap = 0), which blew up there.
  for w in 0 0.5; do
    $BIN bench scenes/tall_dam_break_73k.json --backend cuda --steps 100 --warmup 10 --set solver.warm_start=$w \
      --csv "$OUT/warm$w-73k.csv" >"$OUT/warm$w-73k.log" 2>&1 && note "$(bench_line warm$w-73k "$OUT/warm$w-73k.csv")"
  done
  for c in "0 0.02" "0.5 0.02" "0.5 0"; do
    read -r w cap <<<"$c"
    $BIN bench scenes/tall_dam_break_73k.json --backend cuda --steps 50 --warmup 10 --set solver.warm_start=$w \
      --set solver.warm_start_cap=$cap --set particle_radius=0.010638298 --csv "$OUT/warm$w-cap$cap-1m.csv" \
      >"$OUT/warm$w-cap$cap-1m.log" 2>&1 && note "$(bench_line warm$w-cap$cap-1m "$OUT/warm$w-cap$cap-1m.csv")" ||
      note "warm $w cap $cap 1M: FAILED ($(tail -2 "$OUT/warm$w-cap$cap-1m.log" | tr '\n' ' '))"
  done
  # WARM_10M=1 adds the 9.8M column (steps 11-60; its set-up takes a minute).
  [ -z "${WARM_10M:-}" ] || { $BIN bench scenes/tall_dam_break_73k.json --backend cuda --steps 50 --warmup 10 \
    --set solver.warm_start=0.5 --set particle_radius=0.005 --csv "$OUT/warm0.5-10m.csv" >"$OUT/warm0.5-10m.log" 2>&1 &&
    note "$(bench_line warm0.5-10m "$OUT/warm0.5-10m.csv")"; }
fi

if has grid; then
  # Issue 19's grid build and the rest of the step, kernel by kernel (DFPBF_CUDA_KERNEL_TIMES=1,
  # cuda/kernel_timer.cuh): the tall column at 73.4k and 1M, with Chebyshev (the fastest solver
  # there); the summary gets each run's line and its dearest kernels. Each size runs with the
  # rows from two walks of the cells (DFPBF_CUDA_ROW_SCRATCH=0, the default) and from one
  # (scratch 1: the fill copies the count's hits), the two one after the other; the summary gets
  # the count and fill kernels of the second. GRID_LANES=1 adds the walks with 1 and 8 threads a
  # particle (4 is the default) at the same sizes.
  for r in 0.025 0.010638298; do
    for rs in 0 1; do
      tag=grid-kernels-r$r$([ $rs = 1 ] && echo -scratch)
      DFPBF_CUDA_ROW_SCRATCH=$rs DFPBF_CUDA_KERNEL_TIMES=1 $BIN bench scenes/tall_dam_break_73k.json --backend cuda \
        --steps 30 --warmup 5 --set particle_radius=$r --set solver.acceleration=chebyshev --csv "$OUT/$tag.csv" \
        >"$OUT/$tag.log" 2>&1 &&
        { note "$(bench_line $tag "$OUT/$tag.csv")";
          if [ $rs = 0 ]; then
            note "$(sed -n '/^kernel (timed one by one)/,/^all timed kernels/p' "$OUT/$tag.log" | head -14)"
          else
            note "$(grep -E '^ *(count_neighbours|fill_neighbours|scan_rows)' "$OUT/$tag.log")"
          fi; } ||
        note "$tag: FAILED ($(tail -2 "$OUT/$tag.log" | tr '\n' ' '))"
    done
  done
  [ -z "${GRID_LANES:-}" ] || for r in 0.025 0.010638298; do
    for l in 1 8; do
      DFPBF_CUDA_LANES=$l $BIN bench scenes/tall_dam_break_73k.json --backend cuda --steps 30 --warmup 5 \
        --set particle_radius=$r --csv "$OUT/grid-lanes$l-r$r.csv" >"$OUT/grid-lanes$l-r$r.log" 2>&1 &&
        note "$(bench_line grid-lanes$l-r$r "$OUT/grid-lanes$l-r$r.csv")" ||
        note "grid lanes $l r=$r: FAILED ($(tail -2 "$OUT/grid-lanes$l-r$r.log" | tr '\n' ' '))"
    done
  done
fi

if has lanes; then
  # Threads a particle for the neighbour-walking kernels (DFPBF_CUDA_LANES), at two sizes.
  for l in 1 2 4 8 16; do
    DFPBF_CUDA_LANES=$l $BIN bench scenes/dam_break_73k.json --backend cuda --steps 40 --warmup 10 \
      --csv "$OUT/lanes$l-73k.csv" >"$OUT/lanes$l-73k.log" 2>&1 && note "$(bench_line lanes$l-73k "$OUT/lanes$l-73k.csv")"
  done
  # What the per-cell ordering of the sort (bit-identical runs) costs: the same runs without it.
  DFPBF_CUDA_DETERMINISTIC=0 $BIN bench scenes/dam_break_73k.json --backend cuda --steps 60 --warmup 10 \
    --csv "$OUT/nondet-73k.csv" >"$OUT/nondet-73k.log" 2>&1 && note "$(bench_line nondet-73k "$OUT/nondet-73k.csv")"
  DFPBF_CUDA_DETERMINISTIC=0 $BIN bench scenes/dam_break_73k.json --backend cuda --steps 15 --warmup 5 \
    --set particle_radius=0.010638298 --csv "$OUT/nondet-1m.csv" >"$OUT/nondet-1m.log" 2>&1 &&
    note "$(bench_line nondet-1m "$OUT/nondet-1m.csv")"
  for l in 1 8; do  # 4, the default, is scale1m's run
    DFPBF_CUDA_LANES=$l $BIN bench scenes/dam_break_73k.json --backend cuda --steps 15 --warmup 5 \
      --set particle_radius=0.010638298 --csv "$OUT/lanes$l-1m.csv" >"$OUT/lanes$l-1m.log" 2>&1 &&
      note "$(bench_line lanes$l-1m "$OUT/lanes$l-1m.csv")"
  done
fi

if has random; then
  (cd $BUILD && DFPBF_RANDOM_SCENES_BACKEND=cuda DFPBF_RANDOM_SCENES_PARTICLES=20000:200000 \
     DFPBF_RANDOM_SCENES=${RANDOM_SCENES:-40} DFPBF_RANDOM_SCENES_SEED=${RANDOM_SEED:-1001} \
     timeout 420 ./tests/dfpbf_tests --gtest_filter='RandomScenes.*' >"$OUT/random-cuda.log" 2>&1)
  note "random scenes on cuda: rc $? $(grep -E '^random scenes' "$OUT/random-cuda.log")"
  grep -E '^\[  (PASSED|FAILED|SKIPPED) |seed [0-9]+ \(' "$OUT/random-cuda.log" | head -12
fi

if has tables; then
  tools/paper-tables.sh --backend cuda --bin $BIN --out "$OUT/tables" >"$OUT/tables.md" 2>"$OUT/tables.err"
  note "paper tables: rc $? ($OUT/tables.md)"
  cat "$OUT/tables.md" "$OUT/tables.err"
fi

if has reproduce; then
  python3 tools/reproduce.py --backend cuda --bin $BIN --out "$OUT/reproduce" --report "$OUT/reproduce/REPRODUCTION.md" \
    ${REPRODUCE_PARTS:+--parts "$REPRODUCE_PARTS"} --prune-frames >"$OUT/reproduce.log" 2>&1
  note "reproduce (full mode): rc $? ($OUT/reproduce/REPRODUCTION.md), $(grep -c '\] .* failed (' "$OUT/reproduce.log") failed runs"
  grep -E 'failed|unavailable' "$OUT/reproduce.log" | head -20
fi

stress_run() {  # name scene args...: a whole run, its last line and safeguards in the summary
    local name=$1 scene=$2; shift 2
    $BIN run "$scene" --backend cuda --no-frames --quiet --out "$OUT/stress/$name" "$@" >"$OUT/stress/$name.log" 2>&1
    local rc=$?
    note "stress $name: rc $rc; $(grep -E '^done:|failed|error' "$OUT/stress/$name.log" | head -1 | cut -c1-160); $(grep -E 'safeguards' "$OUT/stress/$name.log" | sed 's/^ *//' | cut -c1-160)"
    local stats
    stats=$(python3 - "$OUT/stress/$name" <<'PY'
import csv, glob, sys
f = (glob.glob(sys.argv[1] + "/metrics.csv") + glob.glob(sys.argv[1] + "/metrics.csv.partial"))[:1]
rows = list(csv.DictReader(open(f[0]))) if f else []
if rows:
    print("%d steps, vmax %.2f m/s, rho_max %.4f, density iterations %.1f a step, %.2f ms a step" % (
        len(rows), max(float(r["velocity_max"]) for r in rows), max(float(r["density_max"]) for r in rows),
        sum(float(r["density_iterations"]) for r in rows) / len(rows), sum(float(r["ms_total"]) for r in rows) / len(rows)))
PY
)
    [ -z "$stats" ] || note "   $stats"
}
mkdir -p "$OUT/stress"
if has stress; then
  stress_run off_lattice_corner scenes/stress/off_lattice_corner.json
  for m in rdfpbf dfpbf; do
    for l in 1 2 4 8; do
      DFPBF_CUDA_LANES=$l stress_run thrown-$m-lanes$l scenes/stress/blocks_thrown_4ms.json --method $m
    done
    DFPBF_CUDA_DETERMINISTIC=0 stress_run thrown-$m-nondet scenes/stress/blocks_thrown_4ms.json --method $m
  done
fi
# The main job at scale: Figure 9's wind block at 1.0M particles for its whole 15 s.
has wind1m15s && stress_run wind-1m-15s scenes/wind_block_x18_z05.json --set particle_radius=0.010638298
# The 9.8M dam break (the tall 73.4k block at r = 0.005) past step 53, where it used to blow up.
has tall10m && stress_run tall-10m-70steps scenes/tall_dam_break_73k.json --set particle_radius=0.005 --steps 70

if has paper1m; then
  # Issue 19: the paper's (corrected) dam break and Figure 9's wind block (its wind blowing in its
  # pulses) at 1.0M particles, with the chebyshev stage's solvers (solver_args).
  for s in dam_break_73k wind_block_x18_z05; do
    for a in none chebyshev warm delay5; do
      solver_args $a
      $BIN bench scenes/$s.json --backend cuda --steps 50 --warmup 10 --set particle_radius=0.010638298 \
        "${extra[@]}" --csv "$OUT/bench-cuda-1m-$s-$a.csv" >"$OUT/bench-cuda-1m-$s-$a.log" 2>&1 &&
        note "$(bench_line 1m-$s-$a "$OUT/bench-cuda-1m-$s-$a.csv")" ||
        note "1m $s $a: FAILED ($(tail -2 "$OUT/bench-cuda-1m-$s-$a.log" | tr '\n' ' '))"
    done
  done
  # The whole 15 s of the wind block at 1.0M (the target: it runs, within 5 ms a step), with the
  # fastest of the three at 1M on the tall column.
  stress_run wind-1m-15s-warm scenes/wind_block_x18_z05.json --set particle_radius=0.010638298 \
    --set solver.acceleration=chebyshev --set solver.warm_start=0.5
fi

if has bodies; then
  mkdir -p "$OUT/bodies"
  (cd $BUILD && ./tests/dfpbf_tests --gtest_filter='BodyTrajectories.*:Cuda.*Bod*:Cuda.Moving*' >"$OUT/bodies/gpu-tests.log" 2>&1)
  note "body gpu tests: $(grep -E '^\[  (PASSED|FAILED|SKIPPED) ' "$OUT/bodies/gpu-tests.log" | tr '\n' ' ')"
  grep -E '^\[  FAILED|Failure' -A3 "$OUT/bodies/gpu-tests.log" | head -20
  (cd $BUILD && DFPBF_BODY_SCENES=cuda:shipped timeout 240 ./tests/dfpbf_tests --gtest_filter='BodyScenes.*' >"$OUT/bodies/scenes.log" 2>&1)
  note "body scenes (shipped r, cuda): $(grep -E 'inside a body' "$OUT/bodies/scenes.log" | tr '\n' ';')"
  # The floating cube against resolution (bench/RESULTS.md, "Issue 17, the floating cube against
  # resolution"): its share under water at 10 r to 60 r a side.
  (cd $BUILD && DFPBF_ARCHIMEDES_BACKEND=cuda DFPBF_ARCHIMEDES_RADII=0.03,0.015,0.01,0.0075,0.006,0.005 timeout 240 \
    ./tests/dfpbf_tests --gtest_filter='BodyCoupling.FloatingCubeAtTheRadiiAsked' >"$OUT/bodies/archimedes.log" 2>&1)
  note "floating cube against r (cuda): $(grep -E 'from half' "$OUT/bodies/archimedes.log" | tr '\n' ';')"
  compute-sanitizer --tool memcheck --error-exitcode 3 $BIN run scenes/lifebuoy_wind_x18_z05.json --backend cuda \
    --no-frames --quiet --steps 20 --out "$OUT/bodies/memcheck" >"$OUT/bodies/memcheck.log" 2>&1
  note "memcheck lifebuoy 20 steps: rc $? $(grep -E 'ERROR SUMMARY' "$OUT/bodies/memcheck.log" | head -1)"
  for round in 1 2 3; do
    for mode in dynamic static; do
      extra=(); [ $mode = static ] && extra=(--set bodies.0.dynamic=false)
      $BIN bench scenes/lifebuoy_wind_x18_z05.json --backend cuda --steps 300 --warmup 20 "${extra[@]}" \
        --csv "$OUT/bodies/bench-lifebuoy-$mode-$round.csv" >"$OUT/bodies/bench-lifebuoy-$mode-$round.log" 2>&1 &&
        note "$(bench_line lifebuoy-$mode-$round "$OUT/bodies/bench-lifebuoy-$mode-$round.csv")"
    done
  done
  for s in lighthouse_wind_t6_pw075 boat_in_wind; do
    $BIN bench scenes/$s.json --backend cuda --steps 300 --warmup 20 --csv "$OUT/bodies/bench-$s.csv" \
      >"$OUT/bodies/bench-$s.log" 2>&1 && note "$(bench_line $s "$OUT/bodies/bench-$s.csv")"
  done
  # Whole runs: steps a second including everything (bodies.csv, no frames), then frames.
  for s in lighthouse_wind_t6_pw075 lifebuoy_wind_x15_z8 boat_in_wind; do
    t0=$(date +%s.%N)
    $BIN run scenes/$s.json --backend cuda --no-frames --quiet --duration 5 --out "$OUT/bodies/run-$s" >"$OUT/bodies/run-$s.log" 2>&1
    rc=$?
    t1=$(date +%s.%N)
    note "run $s 5 s: rc $rc, $(python3 -c "print('%.0f steps a second' % (1000 / ($t1 - $t0)))") $(grep -E '^done:' "$OUT/bodies/run-$s.log" | cut -c1-120)"
  done
  # The explicit coupling's step-to-step swing of a body's vertical force (docs/physics.md, the
  # added mass): the share of steps where it turns, and its spread about its mean, last 2 s.
  for s in lifebuoy_wind_x15_z8 boat_in_wind; do
    note "force swing $s: $(python3 - "$OUT/bodies/run-$s/bodies.csv" <<'PY'
import csv, statistics, sys
rows = list(csv.DictReader(open(sys.argv[1])))[-400:]
fz = [float(r["fz"]) for r in rows]
d = [b - a for a, b in zip(fz, fz[1:])]
turns = sum(1 for a, b in zip(d, d[1:]) if a * b < 0) / max(1, len(d) - 1)
print("fz mean %.1f N, sd %.1f N, turns at %.0f %% of steps (last %d steps)" % (statistics.mean(fz), statistics.pstdev(fz), 100 * turns, len(fz)))
PY
)"
  done
  $BIN run scenes/lifebuoy_wind_x18_z05.json --backend cuda --duration 2 --quiet --out "$OUT/bodies/frames-lifebuoy" \
    >"$OUT/bodies/frames-lifebuoy.log" 2>&1
  note "lifebuoy 2 s with frames: rc $? $(grep -E 'frames in|particles to GL' "$OUT/bodies/frames-lifebuoy.log" | tr '\n' ' ' | cut -c1-200)"
  # Three frames come back (the archive stays small), the video and bodies.csv whole.
  find "$OUT/bodies/frames-lifebuoy/frames" -name '*.png' | sort | awk 'NR % 25 != 1' | xargs -r rm -f
fi

echo
echo "==================== summary ===================="
printf '%s\n' "${summary[@]}"
