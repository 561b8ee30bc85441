#!/usr/bin/env python3
"""Tests tools/plot-scaling.py (run by ctest as PlotScalingScript).

    tests/plot_scaling_test.py [TOOL]     TOOL: default this file's ../tools/plot-scaling.py

(1) synthetic bench CSVs, two solvers at three particle counts (their names as gpu-check writes
    them, one given as LABEL=FILE): the tool writes a valid PNG and prints each solver's points
    in particle order and the growth of its iterations (the synthetic last over first);
(2) a CSV without the 'total' phase fails with exit status 2 naming the file and the phase, and
    two files of one solver at one particle count fail naming both; no PNG either time;
(3) with matplotlib hidden, the tool says so, exits 3 and writes no PNG.
The refusals need no matplotlib; the rest is skipped (exit 77, ctest's skip) where no Python
here has it.
"""
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from tool_test_support import (hidden_matplotlib_env, png_size, run, run_tool_test,  # noqa: E402
                               write)

HEADER = ("scene,backend,method,fluid_particles,boundary_particles,steps,phase,median_ms,mean_ms,"
          "mean_density_iterations,mean_velocity_iterations")
PHASES = ("grid", "density", "total", "density_per_iteration", "bare_neighbour_pass")
# solver: [(fluid particles, iterations, ms a step)], written out of order on purpose.
RUNS = {"none": [(1000000, 91.0, 31.0), (73000, 19.0, 1.1), (282000, 43.0, 5.0)],
        "chebyshev": [(282000, 14.0, 2.3), (1000000, 35.0, 16.5), (73000, 7.0, 0.74)]}
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def bench_csv(path, fluid, iterations, total, phases=PHASES):
    lines = [HEADER]
    for p in phases:
        ms = total if p == "total" else total / 10.0
        lines.append(f"tall,cuda (test card),rdfpbf,{fluid},{2 * fluid},50,{p},{ms},{ms},{iterations},1")
    write(path, lines)


def synthetic(d):
    args = []
    for solver, points in RUNS.items():
        for fluid, it, ms in points:
            path = os.path.join(d, f"bench-cuda-tall-{solver}-r{fluid}.0.csv")
            bench_csv(path, fluid, it, ms)
            args.append(path if solver == "none" else f"cheb={path}")
    return args


def plots(python, tool, d):
    out = os.path.join(d, "scaling.png")
    rc, so, se = run(python, tool, synthetic(d) + ["-o", out])
    check(rc == 0, f"synthetic runs: exit status 0 (got {rc}: {se.strip()})")
    size = png_size(out) if os.path.exists(out) else None
    check(size is not None and size[0] > 300 and size[1] > 300, f"a PNG of a sensible size (got {size})")
    for label, key in (("none", "none"), ("cheb", "chebyshev")):
        points = sorted(RUNS[key])
        line = next((x for x in so.splitlines() if x.startswith(f"plot-scaling: {label}:")), "")
        counts = [int(c.replace(",", "")) for c in re.findall(r"([\d,]+): [\d.]+ it\.", line)]
        check(counts == [p[0] for p in points], f"{label}: points in particle order (got {counts})")
        growth = re.search(r"iterations x([\d.]+)", line)
        expected = points[-1][1] / points[0][1]
        check(growth is not None and abs(float(growth.group(1)) - expected) < 0.006,
              f"{label}: growth x{expected:.2f} (got {growth.group(1) if growth else line!r})")


def refusals(python, tool, d):
    no_total = os.path.join(d, "bench-cuda-tall-none-r1.csv")
    bench_csv(no_total, 1000, 5.0, 1.0, phases=[p for p in PHASES if p != "total"])
    out = os.path.join(d, "refused.png")
    rc, _, se = run(python, tool, [no_total, "-o", out])
    check(rc == 2 and no_total in se and "'total'" in se, f"no 'total' phase: exit 2 naming it (got {rc}: {se.strip()})")
    a, b = os.path.join(d, "bench-cuda-tall-x-r1.csv"), os.path.join(d, "bench-cuda-tall-x-r2.csv")
    bench_csv(a, 1000, 5.0, 1.0)
    bench_csv(b, 1000, 6.0, 1.0)
    rc, _, se = run(python, tool, [a, b, "-o", out])
    check(rc == 2 and a in se and b in se, f"one solver twice at one count: exit 2 naming both (got {rc}: {se.strip()})")
    check(not os.path.exists(out), "refused: no PNG")


def without_matplotlib(python, tool, d):
    env = hidden_matplotlib_env(d)
    out = os.path.join(d, "nompl.png")
    rc, _, err = run(python, tool, synthetic(d) + ["-o", out], env=env)
    check(rc == 3, f"no matplotlib: exit status 3 (got {rc})")
    check("plot-scaling: needs matplotlib" in err, f"no matplotlib: the message says so (got {err.strip()!r})")
    check(not os.path.exists(out), "no matplotlib: no PNG")


def main():
    return run_tool_test("plot-scaling", failures, refusals, plots, without_matplotlib)


if __name__ == "__main__":
    sys.exit(main())
