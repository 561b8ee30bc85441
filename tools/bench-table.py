#!/usr/bin/env python3
"""Markdown table rows from the CSV files `dfpbf bench --csv` writes, one row a file, in the
columns bench/RESULTS.md uses, so a GPU run's figures go into the results file as measured.

  python3 tools/bench-table.py OUT/bench-cuda-73k.csv OUT/bench-cuda-r*.csv
  python3 tools/bench-table.py --summary-line LABEL FILE.csv   # one line of every phase (gpu-check's summary)

Each row: the file's name, backend, fluid and boundary particles, timed steps, the median step,
the mean density iterations, the median density iteration and the bare neighbour pass (and the
one as a multiple of the other, issue 3's "≤ 2.5 bare passes"), the grid phase, fluid
particle-steps a second (fluid particles / median step) and device bytes a fluid particle.
Exit status 2, with the file, line and column named, for a file that is not such a CSV.
"""
import csv
import math
import os
import sys

COLUMNS = ("backend", "fluid_particles", "boundary_particles", "steps", "phase", "median_ms",
           "mean_density_iterations")
PHASES = ("total", "grid", "density_per_iteration", "bare_neighbour_pass")


class BadInput(Exception):
    pass


def number(path, line, column, text):
    try:
        value = float(text)
    except (TypeError, ValueError):  # TypeError: a short line leaves the column without a value
        got = "nothing (the line is short)" if text is None else f"'{text}'"
        raise BadInput(f"{path}: line {line}, column {column}: expected a number, got {got}")
    if not math.isfinite(value):
        raise BadInput(f"{path}: line {line}, column {column}: expected a finite number, got '{text}'")
    return value


def read(path):
    """The phases' medians and the run's counts from one bench CSV."""
    try:
        with open(path, newline="") as f:
            reader = csv.DictReader(f)
            missing = [c for c in COLUMNS if c not in (reader.fieldnames or [])]
            if missing:
                raise BadInput(f"{path}: no column {', '.join(repr(c) for c in missing)} "
                               "(expected a CSV written by `dfpbf bench --csv`)")
            rows = list(reader)
    except OSError as e:
        raise BadInput(f"{path}: cannot read it: {e.strerror}")
    except (csv.Error, UnicodeDecodeError) as e:
        raise BadInput(f"{path}: not a CSV file: {e}")
    if not rows:
        raise BadInput(f"{path}: a header and no rows (expected a CSV written by `dfpbf bench --csv`)")
    medians = {}
    for k, r in enumerate(rows, start=2):  # line 1 is the header
        medians[r["phase"]] = number(path, k, "median_ms", r["median_ms"])
    for p in PHASES:
        if p not in medians:
            raise BadInput(f"{path}: no row for the phase '{p}' (expected a CSV written by `dfpbf bench --csv`)")
    first = rows[0]
    run = {c: number(path, 2, c, first[c]) for c in
           ("fluid_particles", "boundary_particles", "steps", "mean_density_iterations")}
    if medians["total"] <= 0:
        raise BadInput(f"{path}: the phase 'total' has median_ms {medians['total']}: expected a time above 0")
    run["mean_velocity_iterations"] = (number(path, 2, "mean_velocity_iterations", first["mean_velocity_iterations"])
                                       if "mean_velocity_iterations" in first else float("nan"))
    return first["backend"], run, medians


def summary_line(label, path):
    """Every phase of one run on one line, for tools/gpu-check.sh's summary table."""
    _, run, m = read(path)
    for p in ("alpha", "density", "viscosity", "divergence", "wind"):
        if p not in m:
            raise BadInput(f"{path}: no row for the phase '{p}' (expected a CSV written by `dfpbf bench --csv`)")
    fluid = int(run["fluid_particles"])
    return (f"{label:>14} fluid {fluid:>9} bnd {int(run['boundary_particles']):>9} "
            f"step {m['total']:8.3f} ms  grid {m['grid']:7.3f} alpha {m['alpha']:6.3f} dens {m['density']:8.3f} "
            f"({run['mean_density_iterations']:5.2f} it, {m['density_per_iteration']:6.3f}/it) "
            f"visc {m['viscosity']:6.3f} div {m['divergence']:7.3f} ({run['mean_velocity_iterations']:4.2f} it) "
            f"wind {m['wind']:6.3f} ({100 * m['wind'] / m['total']:.2f} %)  "
            f"{fluid / (m['total'] * 1e-3):.3g} particle-steps/s  bare {m['bare_neighbour_pass']:.3f} ms  "
            f"{m.get('device_bytes_per_fluid_particle', 0.0):.0f} B/particle")


def sig(x, digits=4):
    return f"{x:.{digits}g}"


def row(path):
    backend, run, m = read(path)
    fluid = int(run["fluid_particles"])
    per_it, bare = m["density_per_iteration"], m["bare_neighbour_pass"]
    ratio = sig(per_it / bare, 3) if bare > 0 else "—"
    device_bytes = m.get("device_bytes_per_fluid_particle", 0.0)
    cells = [os.path.basename(path), backend, f"{fluid:,}", f"{int(run['boundary_particles']):,}",
             str(int(run["steps"])), sig(m["total"]), sig(run["mean_density_iterations"]), sig(per_it),
             sig(bare), ratio, sig(m["grid"]), f"{fluid / (m['total'] * 1e-3):.3g}",
             f"{device_bytes:.0f}" if device_bytes > 0 else "—"]
    return "| " + " | ".join(cells) + " |"


def main(argv):
    if not argv or argv[0] in ("-h", "--help"):
        print(__doc__.strip(), file=sys.stdout if argv else sys.stderr)
        return 0 if argv else 2
    if argv[0] == "--summary-line":
        if len(argv) != 3:
            print("bench-table: --summary-line takes a label and one CSV file", file=sys.stderr)
            return 2
        try:
            print(summary_line(argv[1], argv[2]))
        except BadInput as e:
            print(f"bench-table: {e}", file=sys.stderr)
            return 2
        return 0
    header = ["file", "backend", "fluid", "boundary", "steps", "step, ms", "density iterations (mean)",
              "ms an iteration", "bare pass, ms", "iteration / bare pass", "grid, ms",
              "fluid particle-steps/s", "device B / fluid particle"]
    try:
        rows = [row(p) for p in argv]
    except BadInput as e:
        print(f"bench-table: {e}", file=sys.stderr)
        return 2
    print("| " + " | ".join(header) + " |")
    print("|" + "---|" * len(header))
    print("\n".join(rows))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
