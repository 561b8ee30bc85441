#!/usr/bin/env python3
"""Tests tools/plot-bodies.py (run by ctest as PlotBodiesScript).

    tests/plot_bodies_test.py [TOOL]     TOOL: default this file's ../tools/plot-bodies.py

(1) a synthetic bodies.csv with two bodies, each heaving A sin(2 pi (t - t1) / T) about its own
    height (its first sample at the mean, its peaks sampled): the tool writes a valid PNG (the
    signature, an IHDR of a sensible size, more than a few KiB) and prints each body's heave range
    as -A..+A; --bodies and -o pick one body and another file;
(2) a CSV whose header lacks 'z' fails with exit status 2, a message naming 'z', and no PNG;
(3) a non-numeric value fails with exit status 2 and a message naming its line and column;
    and the other refusals (no such file, no rows, an unknown body name) exit 2 with no PNG;
(4) with matplotlib hidden, the tool says so and exits 3, writing no PNG.
The refusals, (2) and (3), need no matplotlib and run anyway. The rest needs a Python with
matplotlib: this one, the python3 on the PATH or /usr/bin/python3 (Debian's
python3-matplotlib serves the last, which need not be the first on the PATH); with none, it
says so and exits 77, ctest's skip (SKIP_RETURN_CODE).
"""
import math
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from tool_test_support import (hidden_matplotlib_env, png_size, run, run_tool_test,  # noqa: E402
                               write)

HEADER = ("step,time,body,name,x,y,z,qw,qx,qy,qz,roll_deg,pitch_deg,yaw_deg,"
          "vx,vy,vz,wx,wy,wz,fx,fy,fz,tx,ty,tz")
DT = 0.01
STEPS = 200
PERIOD = 1.0
# (id, name, z0, heave amplitude): the ids written in the order 2, 1 to see that the order of rows
# does not matter.
BODIES = ((1, "buoy", 1.5, 0.25), (2, "hull", 3.0, 0.1))
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def rows(columns=HEADER.split(",")):
    """The synthetic log's lines (the header first), with only the given columns."""
    lines = [",".join(columns)]
    for step in range(1, STEPS + 1):
        t = step * DT
        phase = 2 * math.pi * (step - 1) * DT / PERIOD
        for ident, name, z0, amp in sorted(BODIES, reverse=True):
            v = {"step": step, "time": t, "body": ident, "name": name,
                 "x": 0.5 * ident, "y": 0.0, "z": z0 + amp * math.sin(phase),
                 "qw": 1.0, "qx": 0.0, "qy": 0.0, "qz": 0.0,
                 "roll_deg": 5 * math.sin(phase), "pitch_deg": 2 * math.cos(phase),
                 # yaw drifts through 180 to -180 for the hull: the wrap is drawn as a break.
                 "yaw_deg": ((170 + 40 * step / STEPS + 180) % 360) - 180 if ident == 2 else 0.0,
                 "vx": 0.1, "vy": 0.0, "vz": amp * 2 * math.pi / PERIOD * math.cos(phase),
                 "wx": 0.0, "wy": 0.0, "wz": 0.0,
                 "fx": 0.0, "fy": 0.0, "fz": 1000 * 9.81 * (1 - 0.2 * math.sin(phase)),
                 "tx": 0.0, "ty": 0.0, "tz": 0.0}
            lines.append(",".join(v[c] if isinstance(v[c], str) else repr(v[c]) for c in columns))
    return lines


def refusals(python, tool, d):
    """(2), (3) and the other refusals: exit 2, a message saying what, no PNG."""
    cases = []
    no_z = os.path.join(d, "no_z.csv")
    write(no_z, rows([c for c in HEADER.split(",") if c != "z"]))
    cases.append(("a header without 'z'", no_z, [], r"column 'z'"))
    bad = os.path.join(d, "bad.csv")
    lines = rows()
    fields = lines[7].split(",")
    fields[HEADER.split(",").index("fz")] = "abc"
    lines[7] = ",".join(fields)
    write(bad, lines)
    cases.append(("a non-numeric fz on line 8", bad, [], r"line 8, column 'fz': 'abc' is not a number"))
    empty = os.path.join(d, "empty.csv")
    write(empty, [HEADER])
    cases.append(("a header and no rows", empty, [], r"no rows"))
    cases.append(("no such file", os.path.join(d, "absent.csv"), [], r"absent\.csv: no such file"))
    good = os.path.join(d, "good.csv")
    write(good, rows())
    cases.append(("an unknown --bodies name", good, ["--bodies", "hull,dinghy"], r"no body named 'dinghy'"))
    for what, csv_path, extra, message in cases:
        out = os.path.join(d, "refused.png")
        rc, _, err = run(python, tool, [csv_path, "-o", out] + extra)
        check(rc == 2, "%s: exit status 2 (got %d)" % (what, rc))
        check(re.search(message, err) is not None and os.path.basename(csv_path) in err,
              "%s: the message names the file and says %r (got %r)" % (what, message, err.strip()))
        check(not os.path.exists(out), "%s: no PNG" % what)
        check(not [n for n in os.listdir(d) if n.endswith(".partial")], "%s: no temporary file left" % what)


def heave_ranges(stdout):
    return {m.group(1): (float(m.group(2)), float(m.group(3)))
            for m in re.finditer(r"plot-bodies: (\S+): \d+ rows.*?heave ([-+][\d.]+)\.\.([-+][\d.]+) m",
                                 stdout)}


def plots(python, tool, d):
    """(1): two bodies to the default bodies.png; one, by --bodies, to -o's file."""
    run_dir = os.path.join(d, "run")
    os.mkdir(run_dir)
    csv_path = os.path.join(run_dir, "bodies.csv")
    write(csv_path, rows())
    rc, out, err = run(python, tool, [csv_path])
    check(rc == 0, "two bodies: exit status 0 (got %d; %s)" % (rc, err.strip()))
    png = os.path.join(run_dir, "bodies.png")
    size = png_size(png) if os.path.exists(png) else None
    check(size is not None, "two bodies: bodies.png next to the CSV is a PNG")
    if size:
        check(size[0] >= 600 and size[1] >= 800, "two bodies: the PNG is %dx%d, at least 600x800" % size)
        n = os.path.getsize(png)
        check(n > 20000, "two bodies: the PNG has %d bytes, > 20000" % n)
    ranges = heave_ranges(out)
    for _, name, _, amp in BODIES:
        lo, hi = ranges.get(name, (None, None))
        check(lo is not None and abs(lo + amp) < 1e-3 and abs(hi - amp) < 1e-3,
              "%s: heave printed as -%g..+%g m (got %s..%s)" % (name, amp, amp, lo, hi))
    check(not [n for n in os.listdir(run_dir) if n.endswith(".partial")],
          "two bodies: no temporary file left")
    other = os.path.join(d, "hull.png")
    rc, out, err = run(python, tool, [csv_path, "--bodies", "hull", "-o", other])
    check(rc == 0 and png_size(other) is not None,
          "--bodies hull -o hull.png: a PNG (exit %d; %s)" % (rc, err.strip()))
    check(set(heave_ranges(out)) == {"hull"},
          "--bodies hull: only the hull summed up (got %s)" % sorted(heave_ranges(out)))


def without_matplotlib(python, tool, d):
    """(4): a matplotlib package that fails to import, first on the path: exit 3, the message."""
    env = hidden_matplotlib_env(d)
    csv_path = os.path.join(d, "good.csv")
    write(csv_path, rows())
    out = os.path.join(d, "nompl.png")
    rc, _, err = run(python, tool, [csv_path, "-o", out], env=env)
    check(rc == 3, "no matplotlib: exit status 3 (got %d)" % rc)
    check("plot-bodies: needs matplotlib (Debian: apt-get install python3-matplotlib)" in err,
          "no matplotlib: the message says so (got %r)" % err.strip())
    check(not os.path.exists(out), "no matplotlib: no PNG")


def main():
    return run_tool_test("plot-bodies", failures, refusals, plots, without_matplotlib)


if __name__ == "__main__":
    sys.exit(main())
