#!/usr/bin/env python3
"""Checks what tools/reproduce.py made (run by ctest as ReproductionQuickSmallest).

    tools/check-reproduction.py OUT               check OUT (reproduce.py's --out)
    tools/check-reproduction.py --run-smallest --bin PATH
        run `tools/reproduce.py --smallest` into a new temporary folder, check it, then check
        that the checker itself refuses a bad number and a missing plot (a copy of the output,
        spoiled); the folder is removed when all passed and kept, and named, when not.

What must hold: OUT/manifest.json names the figures and tables, and they exist (a PNG is a PNG of
some size); the report exists and has its tables; no run failed (a method the binary lacks, such
as DFSPH before it lands, may be "unavailable"; the four PBF methods may not); and every number of
a finished run's table row is finite and plausible: density iterations a step between 1 and the
cap (100), velocity iterations between 0 and the cap (at least 1 for the divergence-free methods),
the largest density within 10 % of rest and the mean density error below 10 %, a positive
density-solver time, the validation's front and column finite and in range.
Exit status: 0 all held; 1 something did not, each listed on its own line; 2 bad arguments;
77 (ctest's skip) with --run-smallest where no Python has numpy and matplotlib.
"""
import argparse
import csv
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile

TOOLS = os.path.dirname(os.path.abspath(__file__))
CAP = 100
PBF_METHODS = ("pbf", "rpbf", "dfpbf", "rdfpbf")
DIVERGENCE_FREE = ("dfpbf", "rdfpbf", "dfsph")
# What each part of reproduce.py must leave: (tables, figures). A frame figure's part is
# required only where the mode made runs for it (the smallest case has no Figures 9 and 11).
REQUIRED = {
    "table1": (("table1.csv", "fig5.csv"), ("fig5.png",)),
    "table2": (("table2.csv",), ("fig6.png", "fig7.png")),
    "validation": (("validation.csv",), ("validation.png",)),
    "fig8": ((), ("fig8.png",)),
    "fig9": ((), ("fig9.png",)),
    "fig11": ((), ("fig11.png",)),
    "fig13": ((), ("fig13.png",)),
}
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
MIN_PNG_BYTES = 5000


def number(row, key):
    try:
        return float(row[key])
    except (KeyError, TypeError, ValueError):
        return math.nan


def in_range(errors, where, key, value, low, high):
    if not (math.isfinite(value) and low <= value <= high):
        errors.append(f"{where}: {key} = {value} is not within [{low}, {high}]")


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def check_run_rows(errors, path, rows, kind):
    """Table 1 and Table 2 rows: a failed run is an error, an unavailable one only for a method
    that is not one of the PBF family; a finished row's numbers must be plausible."""
    for i, r in enumerate(rows, 2):
        where = f"{os.path.basename(path)} line {i} ({r.get('method')}, {r.get('eta') or r.get('scene')})"
        status = r.get("status")
        if status == "unavailable" and r.get("method") not in PBF_METHODS:
            continue
        if status != "ok":
            errors.append(f"{where}: the run's status is '{status}'")
            continue
        in_range(errors, where, "density_iterations", number(r, "density_iterations"), 1, CAP)
        in_range(errors, where, "density_max", number(r, "density_max"), 0.9, 1.1)
        if kind == "table1":
            low = 1 if r.get("method") in DIVERGENCE_FREE else 0
            in_range(errors, where, "velocity_iterations", number(r, "velocity_iterations"), low, CAP)
            in_range(errors, where, "density_error_mean", number(r, "density_error_mean"), 0, 0.1)
        else:
            in_range(errors, where, "ms_density", number(r, "ms_density"), 1e-6, 1e9)
            in_range(errors, where, "speedup_over_paper", number(r, "speedup_over_paper"), 1e-6, 1e9)


def check_series(errors, path, rows):
    name = os.path.basename(path)
    if name == "fig5.csv":
        for i, r in enumerate(rows, 2):
            in_range(errors, f"{name} line {i}", "density_max", number(r, "density_max"), 0.9, 1.1)
    if name == "validation.csv":
        if not rows:
            errors.append(f"{name}: no rows (no validation run finished)")
        for i, r in enumerate(rows, 2):
            in_range(errors, f"{name} line {i}", "Z", number(r, "Z"), 0.5, 50)
            in_range(errors, f"{name} line {i}", "H", number(r, "H"), 0, 1.2)


def check_png(errors, path):
    try:
        with open(path, "rb") as f:
            head = f.read(8)
        size = os.path.getsize(path)
    except OSError:
        errors.append(f"{path}: missing")
        return
    if head != PNG_SIGNATURE or size < MIN_PNG_BYTES:
        errors.append(f"{path}: not a PNG of at least {MIN_PNG_BYTES} bytes ({size} bytes)")


def check(out):
    """Returns the list of what did not hold in OUT (empty: all held)."""
    errors = []
    try:
        with open(os.path.join(out, "manifest.json")) as f:
            manifest = json.load(f)
    except (OSError, ValueError) as e:
        return [f"{out}/manifest.json: cannot read it ({e}): did tools/reproduce.py run into {out}?"]
    tables = {os.path.basename(p): p for p in manifest.get("tables", [])}
    required_tables, required_figures = required(manifest)
    for name in required_tables:
        if name not in tables:
            errors.append(f"{out}/tables/{name}: not made")
    for name, path in tables.items():
        if not os.path.exists(path):
            errors.append(f"{path}: listed in the manifest but missing")
            continue
        rows = read_csv(path)
        if name in ("table1.csv", "table2.csv"):
            if not rows:
                errors.append(f"{path}: no rows")
            check_run_rows(errors, path, rows, name[:-4])
        check_series(errors, path, rows)
    made = {os.path.basename(p) for p in manifest.get("figures", [])}
    for name in required_figures:
        if name not in made:
            errors.append(f"{out}/figures/{name}: not made" + ("" if manifest.get("plots") else " (no matplotlib)"))
    for path in manifest.get("figures", []):
        check_png(errors, path)
    errors += [f"run {n}: {s}" for n, s in manifest.get("runs", {}).items() if s == "failed"]
    check_report(errors, manifest.get("report", ""), manifest.get("parts", []))
    return errors


def required(manifest):
    """The tables and figures the manifest's parts must have made."""
    tables, figures = [], []
    runs = manifest.get("runs", {})
    for part in manifest.get("parts", []):
        if part.startswith("fig") and not any(name.startswith(part + "-") for name in runs):
            continue
        t, f = REQUIRED.get(part, ((), ()))
        tables += t
        figures += f
    return tables, figures


def check_report(errors, path, parts):
    try:
        with open(path) as f:
            text = f.read()
    except OSError:
        errors.append(f"report {path}: missing")
        return
    headings = {"table1": ("## Table 1", "## Figure 5"), "table2": ("## Table 2",), "validation": ("## Validation",)}
    for heading in (h for part in parts for h in headings.get(part, ())):
        if heading not in text:
            errors.append(f"report {path}: no '{heading}' section")


# ---------------------------------------------------------------------------------------------
# --run-smallest: make the output, check it, and check that the checker can fail.

def spoiled_copy_fails(out):
    """The checker must refuse a table with an impossible number and an output with a plot
    missing: returns what it failed to refuse (empty: it refused both)."""
    problems = []
    with tempfile.TemporaryDirectory(prefix="reproduction-spoiled-") as tmp:
        copy = os.path.join(tmp, "out")
        shutil.copytree(out, copy, ignore=shutil.ignore_patterns("runs"))
        manifest_path = os.path.join(copy, "manifest.json")
        with open(manifest_path) as f:
            manifest = json.load(f)
        manifest["tables"] = [p.replace(out, copy, 1) for p in manifest["tables"]]
        manifest["figures"] = [p.replace(out, copy, 1) for p in manifest["figures"]]
        with open(manifest_path, "w") as f:
            json.dump(manifest, f)
        table1 = os.path.join(copy, "tables", "table1.csv")
        rows = read_csv(table1)
        ok_rows = [r for r in rows if r["status"] == "ok"]
        if ok_rows:
            ok_rows[0]["density_iterations"] = "nan"
            with open(table1, "w", newline="") as f:
                w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
                w.writeheader()
                w.writerows(rows)
            if not any("density_iterations = nan" in e for e in check(copy)):
                problems.append("a nan in table1.csv was not refused")
        os.remove(os.path.join(copy, "figures", "fig5.png"))
        if not any("fig5.png" in e for e in check(copy)):
            problems.append("a missing fig5.png was not refused")
    return problems


def python_with_plots():
    for py in (sys.executable, shutil.which("python3"), "/usr/bin/python3"):
        if py and subprocess.run([py, "-c", "import numpy, matplotlib"], capture_output=True).returncode == 0:
            return py
    return None


def run_smallest(binary):
    py = python_with_plots()
    if not py:
        print("check-reproduction: no Python here has numpy and matplotlib (Debian: python3-matplotlib); skipped")
        return 77
    out = tempfile.mkdtemp(prefix="reproduction-smallest-")
    cmd = [py, os.path.join(TOOLS, "reproduce.py"), "--smallest", "--bin", binary, "--out", out]
    print("check-reproduction: " + " ".join(cmd), flush=True)
    if subprocess.run(cmd).returncode != 0:
        print(f"check-reproduction: reproduce.py failed; its output is kept in {out}")
        return 1
    errors = check(out)
    if not errors:
        errors = [f"checker self-test: {p}" for p in spoiled_copy_fails(out)]
        if not errors:
            print("check-reproduction: self-test: a nan in table1.csv and a missing fig5.png are both refused")
    return finish(errors, out, remove=True)


def finish(errors, out, remove=False):
    for e in errors:
        print(f"check-reproduction: {e}")
    if errors:
        print(f"check-reproduction: {len(errors)} problem(s) in {out}")
        return 1
    print(f"check-reproduction: {out}: every table number finite and plausible, every CSV and plot there")
    if remove:
        shutil.rmtree(out, ignore_errors=True)
    return 0


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out", nargs="?", help="reproduce.py's --out folder")
    ap.add_argument("--run-smallest", action="store_true")
    ap.add_argument("--bin", help="the dfpbf binary (with --run-smallest)")
    a = ap.parse_args(argv)
    if a.run_smallest:
        if not a.bin:
            ap.error("--run-smallest needs --bin")
        return run_smallest(a.bin)
    if not a.out:
        ap.error("give the output folder, or --run-smallest --bin PATH")
    return finish(check(a.out), a.out)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
