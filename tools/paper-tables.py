#!/usr/bin/env python3
"""Table 1 and Table 2 of the paper from `dfpbf run` metrics, beside the paper's numbers.

    tools/paper-tables.py DIR [--card NAME] [--commit HASH]

DIR holds the runs of tools/paper-tables.sh: DIR/table1-<method>-<eta>/metrics.csv and
DIR/table2-<method>-<scene>/metrics.csv. Prints markdown for bench/RESULTS.md: Table 1 as mean
density and velocity iterations a step over the whole run, Table 2 as the mean density-solver time
a step (the metrics' ms_density), each beside the paper's figure. A run that did not finish (its
metrics.csv.partial) is shown with the steps it made and marked.
"""
import argparse
import csv
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from reproduction import paper  # noqa: E402  (the paper's numbers, shared with tools/reproduce.py)

PAPER_TABLE1 = paper.TABLE1  # method: (density, velocity, total) at 0.01 %, and at 0.001 %
PAPER_TABLE2 = paper.TABLE2  # scene: (PBF, RPBF, rDFPBF) ms on the paper's CPU
PAPER_COUNTS = paper.TABLE2_COUNTS


def read_run(path):
    """Means over the steps of one run: iterations, ms_density, steps, finished, safeguards."""
    for name, finished in (("metrics.csv", True), ("metrics.csv.partial", False)):
        f = os.path.join(path, name)
        if os.path.exists(f):
            break
    else:
        return None
    with open(f, newline="") as fh:
        rows = list(csv.DictReader(fh))
    if not rows:
        return {"steps": 0, "finished": finished}
    try:
        n = len(rows)
        mean = lambda key: sum(float(r[key]) for r in rows) / n
        return {
            "steps": n,
            "finished": finished,
            "density": mean("density_iterations"),
            "velocity": mean("velocity_iterations"),
            "ms_density": mean("ms_density"),
            "ms_total": mean("ms_total"),
            "rho_max": max(float(r["density_max"]) for r in rows),
            "capped": sum(1 for r in rows if int(r["density_iterations"]) >= 100 * int(r.get("substeps", 1) or 1)),
            "split": sum(1 for r in rows if int(r.get("substeps", 1) or 1) > 1),
            "bounded": sum(int(r.get("bounded_corrections", 0) or 0) for r in rows),
        }
    except (KeyError, ValueError) as e:
        sys.exit(f"paper-tables: {f}: not a dfpbf metrics.csv ({e})")


def mark(run):
    return "" if run["finished"] else f" (stopped after {run['steps']} steps)"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dir")
    ap.add_argument("--card", default="")
    ap.add_argument("--commit", default="")
    a = ap.parse_args()
    if not os.path.isdir(a.dir):
        sys.exit(f"paper-tables: {a.dir}: no such folder")
    where = ", ".join(x for x in (a.card, f"commit {a.commit}" if a.commit else "") if x)

    for prefix, step in (("table1", "fixed dt = 0.005 s"), ("table1cfl", "CFL step, dt <= 0.005 s")):
        table1(a.dir, prefix, step, where)
    table2(a.dir, where)


def table1(folder, prefix, step, where):
    print(f"Table 1: mean iterations a step over the run, 34.8k dam break, {step}{', ' + where if where else ''}")
    print()
    print("| method | eta | density (ours) | velocity (ours) | total (ours) | paper density | paper velocity | paper total | rho_max | steps at cap |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for eta_name, k in (("0.01 %", 0), ("0.001 %", 1)):
        for m in ("pbf", "dfpbf", "rdfpbf"):
            run = read_run(os.path.join(folder, f"{prefix}-{m}-{'1e-4' if k == 0 else '1e-5'}"))
            pd, pv, pt = PAPER_TABLE1[m][k]
            if not run or run["steps"] == 0:
                print(f"| {m} | {eta_name} | not run | | | {pd} | {pv} | {pt} | | |")
                continue
            print(f"| {m} | {eta_name} | {run['density']:.1f}{mark(run)} | {run['velocity']:.1f} | "
                  f"{run['density'] + run['velocity']:.1f} | {pd} | {pv} | {pt} | {run['rho_max']:.4f} | {run['capped']} |")
    print()


def table2(folder, where):
    print(f"Table 2: mean density-solver time a step, dt = 0.005 s, eta = 0.01 %{', ' + where if where else ''}")
    print()
    print("| particles | PBF ms (paper) | RPBF ms (paper) | rDFPBF ms (paper) | iterations PBF / RPBF / rDFPBF | speed-up rDFPBF |")
    print("|---|---|---|---|---|---|")
    for s in ("19k", "35k", "58k", "73k"):
        cells, its = [], []
        ours_rd = None
        for i, m in enumerate(("pbf", "rpbf", "rdfpbf")):
            run = read_run(os.path.join(folder, f"table2-{m}-{s}"))
            paper = PAPER_TABLE2[s][i]
            if not run or run["steps"] == 0:
                cells.append(f"not run ({paper})")
                its.append("-")
                continue
            cells.append(f"{run['ms_density']:.2f}{mark(run)} ({paper})")
            its.append(f"{run['density']:.1f}")
            if m == "rdfpbf":
                ours_rd = run["ms_density"]
        speed = f"{PAPER_TABLE2[s][2] / ours_rd:.0f}x" if ours_rd else "-"
        print(f"| {PAPER_COUNTS[s]} | " + " | ".join(cells) + f" | {' / '.join(its)} | {speed} |")


if __name__ == "__main__":
    main()
