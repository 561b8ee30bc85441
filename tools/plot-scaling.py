#!/usr/bin/env python3
"""Issue 19's plot: density iterations and ms a step against the fluid particle count, one line
a solver, from the CSV files `dfpbf bench --csv` writes (tools/gpu-check.sh's chebyshev stage
writes one a solver and a radius).

    tools/plot-scaling.py FILE.csv ... [-o OUT.png] [--title TEXT]
    /usr/bin/python3 tools/plot-scaling.py bench/h100-s33/bench-cuda-tall-*-r*.csv \\
        -o bench/h100-s33/scaling.png

A file's solver is LABEL where it is given as LABEL=FILE, else the part of its name between
"bench-cuda-tall-" (or "bench-cuda-", "bench-") and "-r<radius>.csv", else its name. Two panels
share the particle axis (logarithmic): the mean density iterations a step, and the median step
in ms with the issue's real-time line (5 ms: dt = 0.005 s). The title names the backend of the
first file (the card) unless --title says otherwise. One line a solver is printed: its
particle counts, iterations and ms a step, and the growth of its iterations from the smallest to
the largest count; then the PNG's name.

The PNG is written to a temporary name beside OUT and renamed when complete, so a failed run
leaves no half-written OUT. Exit status: 0 done; 2 bad input or arguments (a file that is not such
a CSV, with the file, line and column named; two files of one solver at one particle count; an
output that cannot be written); 3 no matplotlib (Debian: python3-matplotlib, for /usr/bin/python3).
"""
import argparse
import importlib.util
import os
import re
import sys

PROG = "plot-scaling"
REAL_TIME_MS = 5.0  # issue 19's target: a step of dt = 0.005 s within 5 ms
NAME = re.compile(r"^(?:bench-cuda-tall-|bench-cuda-|bench-)?(?P<solver>.+?)-r[0-9.]+\.csv$")


def tool(name):
    """One of this folder's scripts as a module (their names have hyphens)."""
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), name)
    spec = importlib.util.spec_from_file_location(name.replace("-", "_").removesuffix(".py"), path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


bench_table = tool("bench-table.py")  # read(): a bench CSV's counts and phase medians
plot_bodies = tool("plot-bodies.py")  # the PNG written whole, the output checked, matplotlib found or missed
BadInput = bench_table.BadInput


def label_and_path(argument):
    if "=" in argument and not os.path.exists(argument):
        label, path = argument.split("=", 1)
        if label and path:
            return label, path
    m = NAME.match(os.path.basename(argument))
    return (m.group("solver") if m else os.path.basename(argument)), argument


def read_series(arguments):
    """{solver: [(fluid particles, iterations a step, ms a step), ...]} by particle count, and the
    first file's backend."""
    series, backend = {}, None
    seen = {}
    for argument in arguments:
        label, path = label_and_path(argument)
        b, run, medians = bench_table.read(path)
        backend = backend or b
        fluid = int(run["fluid_particles"])
        if (label, fluid) in seen:
            raise BadInput(f"{path}: {label} at {fluid:,} fluid particles is in {seen[(label, fluid)]} "
                           "too; give each solver one file a particle count (LABEL=FILE names a solver)")
        seen[(label, fluid)] = path
        series.setdefault(label, []).append((fluid, run["mean_density_iterations"], medians["total"]))
    for points in series.values():
        points.sort()
    return series, backend


def summary(label, points):
    counts = ", ".join(f"{n:,}: {it:.1f} it. {ms:.3g} ms" for n, it, ms in points)
    growth = points[-1][1] / points[0][1] if points[0][1] > 0 else float("nan")
    return f"{label}: {counts}; iterations x{growth:.2f} from {points[0][0]:,} to {points[-1][0]:,}"


def draw(series, title):
    from matplotlib.figure import Figure
    fig = Figure(figsize=(8, 7), dpi=110)
    fig.suptitle(title, fontsize=10)
    iterations, step = fig.subplots(2, 1, sharex=True)
    for label, points in sorted(series.items()):
        n = [p[0] for p in points]
        iterations.plot(n, [p[1] for p in points], marker="o", label=label)
        step.plot(n, [p[2] for p in points], marker="o", label=label)
    step.axhline(REAL_TIME_MS, color="grey", linestyle="--", linewidth=1, label="real time (5 ms)")
    iterations.set_xscale("log")
    step.set_yscale("log")
    iterations.set_ylabel("density iterations a step")
    step.set_ylabel("ms a step (median)")
    step.set_xlabel("fluid particles")
    for ax in (iterations, step):
        ax.grid(True, which="both", alpha=0.3)
    iterations.legend(fontsize=8)
    step.legend(fontsize=8)
    return fig


def parse_args(argv):
    ap = argparse.ArgumentParser(prog="plot-scaling.py", description=__doc__.split("\n\n")[0])
    ap.add_argument("csv", nargs="+", help="bench CSV files, or LABEL=FILE")
    ap.add_argument("-o", "--output", default="scaling.png", help="the PNG (default scaling.png)")
    ap.add_argument("--title", help="the figure's title (default: the first file's backend)")
    return ap.parse_args(argv)


def main(argv=None):
    a = parse_args(argv)
    try:
        series, backend = read_series(a.csv)
        for argument in a.csv:
            plot_bodies.check_output(a.output, label_and_path(argument)[1])
    except BadInput as e:
        print(f"{PROG}: {e}", file=sys.stderr)
        return 2
    if not plot_bodies.import_matplotlib():
        plot_bodies.say_no_matplotlib(PROG)
        return 3
    for label, points in sorted(series.items()):
        print(f"{PROG}: {summary(label, points)}")
    try:
        plot_bodies.write_png(draw(series, a.title or backend), a.output)
    except OSError as e:
        print(f"{PROG}: cannot write {a.output}: {e.strerror or e}", file=sys.stderr)
        return 2
    print(f"{PROG}: wrote {a.output}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
