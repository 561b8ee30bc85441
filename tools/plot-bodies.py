#!/usr/bin/env python3
"""Plots a run's rigid bodies over time: DIR/bodies.csv (the engine's rigid-body log) to a PNG.

    tools/plot-bodies.py DIR/bodies.csv [-o OUT.png] [--bodies NAME,...]

What it is for: a look at how the floating bodies of a run behaved (a buoy's heave, a hull's
roll and pitch, what the water pushed them with) without a spreadsheet. One figure, stacked
panels sharing the time axis, every body drawn in its own colour in each panel (the legend names
them):
  heave      z of the centre of mass minus its first value (m; vertical is z)
  roll, pitch, yaw (degrees, as logged; a jump of more than 180 degrees, a wrap through +-180,
             is drawn as a break in the line, not a vertical stroke)
  speed      |v| of the centre of mass (m/s)
  Fx, Fy, Fz the fluid's force on the body (N)
The figure's title names the CSV file. One line a body is printed (its rows, time span, heave
range and largest speed), then the PNG's name.

The CSV has one row a step and a body, the header line being
    step,time,body,name,x,y,z,qw,qx,qy,qz,roll_deg,pitch_deg,yaw_deg,vx,vy,vz,wx,wy,wz,fx,fy,fz,tx,ty,tz
Columns are found by name; the ones plotted (step time body name z roll_deg pitch_deg yaw_deg
vx vy vz fx fy fz) must be there, the others may be missing. nan and inf are numbers here (a
diverged run still plots; matplotlib leaves gaps).

The PNG is written to a temporary name beside OUT and renamed when complete, so a failed run
leaves no half-written OUT. Exit status: 0 done; 2 bad input or arguments (a missing file, a
header that lacks a needed column, a non-numeric value, no rows, an unknown --bodies name, an
output that cannot be written), with a message naming the file and what was wrong; 3 no
matplotlib (Debian: python3-matplotlib, for /usr/bin/python3).
"""
import argparse
import csv
import math
import os
import shlex
import sys
import tempfile

PROG = "plot-bodies"
NEEDED = ("step", "time", "body", "name", "z", "roll_deg", "pitch_deg", "yaw_deg",
          "vx", "vy", "vz", "fx", "fy", "fz")
INTEGER = ("step", "body")
FLOATS = tuple(c for c in NEEDED if c not in INTEGER and c != "name")
# (series key, axis label) for the stacked panels, top to bottom.
PANELS = (("heave", "heave (m)"), ("roll_deg", "roll (deg)"), ("pitch_deg", "pitch (deg)"),
          ("yaw_deg", "yaw (deg)"), ("speed", "speed |v| (m/s)"), ("fx", "Fx fluid (N)"),
          ("fy", "Fy fluid (N)"), ("fz", "Fz fluid (N)"))
ANGLES = ("roll_deg", "pitch_deg", "yaw_deg")


class BadInput(Exception):
    """A problem with the input or the arguments, said in words (exit status 2)."""


class Body:
    def __init__(self, ident, name):
        self.ident = ident
        self.name = name
        self.label = name
        self.rows = []  # (step, {column: float})


def parse_number(text, kind, path, line, column):
    try:
        return int(text) if kind is int else float(text)
    except ValueError:
        what = "an integer" if kind is int else "a number"
        raise BadInput("%s: line %d, column '%s': %r is not %s" % (path, line, column, text, what))


def read_bodies(path):
    """The bodies of the CSV at path, in order of their ids, their rows in order of step."""
    if not os.path.exists(path):
        raise BadInput("%s: no such file" % path)
    if os.path.isdir(path):
        raise BadInput("%s: is a folder; give the CSV file (DIR/bodies.csv)" % path)
    try:
        with open(path, newline="", encoding="utf-8-sig") as f:
            return parse_rows(path, csv.reader(f))
    except OSError as e:
        raise BadInput("%s: cannot read: %s" % (path, e.strerror or e))
    except UnicodeDecodeError as e:
        raise BadInput("%s: not a text (UTF-8) file: %s" % (path, e))
    except csv.Error as e:
        raise BadInput("%s: not a readable CSV: %s" % (path, e))


def parse_rows(path, reader):
    header = next(reader, None)
    if header is None or not any(h.strip() for h in header):
        raise BadInput("%s: empty file: no header line (expected one starting step,time,body,name,...)"
                       % path)
    header = [h.strip() for h in header]
    missing = [c for c in NEEDED if c not in header]
    if missing:
        raise BadInput("%s: the header lacks the column%s %s (header: %s)"
                       % (path, "s" if len(missing) > 1 else "",
                          ", ".join("'%s'" % c for c in missing), ",".join(header)))
    at = {c: header.index(c) for c in NEEDED}
    bodies = {}
    count = 0
    for fields in reader:
        line = reader.line_num
        if not fields:
            continue  # a blank line (a trailing newline, say)
        if len(fields) != len(header):
            raise BadInput("%s: line %d has %d fields, the header has %d"
                           % (path, line, len(fields), len(header)))
        step = parse_number(fields[at["step"]].strip(), int, path, line, "step")
        ident = parse_number(fields[at["body"]].strip(), int, path, line, "body")
        values = {c: parse_number(fields[at[c]].strip(), float, path, line, c) for c in FLOATS}
        name = fields[at["name"]].strip()
        body = bodies.get(ident)
        if body is None:
            body = bodies[ident] = Body(ident, name or "body %d" % ident)
        body.rows.append((step, values))
        count += 1
    if count == 0:
        raise BadInput("%s: no rows: the header is there but no step was logged" % path)
    ordered = [bodies[k] for k in sorted(bodies)]
    for b in ordered:
        b.rows.sort(key=lambda r: r[0])  # stable: rows of one step keep their file order
    named = {}
    for b in ordered:
        named.setdefault(b.name, []).append(b)
    for same in named.values():
        if len(same) > 1:  # two ids with one name: the legend tells them apart by id
            for b in same:
                b.label = "%s (body %d)" % (b.name, b.ident)
    return ordered


def pick(bodies, wanted, path):
    """The bodies named in wanted (a comma-separated list of names), in the CSV's order."""
    names = [n.strip() for n in wanted.split(",") if n.strip()]
    if not names:
        raise BadInput("--bodies: no name given (a comma-separated list of body names)")
    known = sorted({b.name for b in bodies})
    unknown = [n for n in names if n not in known]
    if unknown:
        raise BadInput("%s: no body named %s (the bodies: %s)"
                       % (path, ", ".join("'%s'" % n for n in unknown), ", ".join(known)))
    return [b for b in bodies if b.name in names]


def broken_at_wraps(t, values):
    """t and values with a nan put between two neighbours more than 180 apart (an angle's wrap
    through +-180), so that the line breaks there instead of crossing the panel."""
    times, out = [], []
    for i, v in enumerate(values):
        if i and abs(v - values[i - 1]) > 180.0:
            times.append(float("nan"))
            out.append(float("nan"))
        times.append(t[i])
        out.append(v)
    return times, out


def series(body):
    """{panel key: (times, values)} to draw, and {key: values} (no breaks) to sum up."""
    t = [r[1]["time"] for r in body.rows]
    z0 = body.rows[0][1]["z"]
    s = {"heave": [r[1]["z"] - z0 for r in body.rows],
         "speed": [math.sqrt(r[1]["vx"] ** 2 + r[1]["vy"] ** 2 + r[1]["vz"] ** 2) for r in body.rows]}
    for c in ("fx", "fy", "fz") + ANGLES:
        s[c] = [r[1][c] for r in body.rows]
    plotted = {k: (t, v) for k, v in s.items()}
    for c in ANGLES:
        plotted[c] = broken_at_wraps(t, s[c])
    return plotted, s


def finite(values):
    return [v for v in values if math.isfinite(v)]


def summary(body, s):
    t = [r[1]["time"] for r in body.rows]
    heave, speed = finite(s["heave"]), finite(s["speed"])
    text = "%s: %d rows, t %g..%g s" % (body.label, len(body.rows), min(t), max(t))
    if heave:
        text += ", heave %+.4f..%+.4f m" % (min(heave), max(heave))
    if speed:
        text += ", |v| max %.4g m/s" % max(speed)
    return text


def colours(n):
    """n distinct colours: tab10, tab20 past 10 bodies, turbo's range past 20."""
    try:
        from matplotlib import colormaps
        cmap = colormaps.__getitem__
    except ImportError:  # matplotlib before 3.5
        from matplotlib import cm
        cmap = cm.get_cmap
    if n <= 10:
        return [cmap("tab10")(i) for i in range(n)]
    if n <= 20:
        return [cmap("tab20")(i) for i in range(n)]
    return [cmap("turbo")(i / (n - 1)) for i in range(n)]


def draw(bodies, title):
    """The figure (matplotlib's Agg canvas, no display)."""
    from matplotlib.figure import Figure
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    ncol = min(len(bodies), 5)
    legend_rows = -(-len(bodies) // ncol)
    top_in = 0.75 + 0.25 * legend_rows  # the title and the legend above the panels
    height = 1.55 * len(PANELS) + top_in + 0.6
    fig = Figure(figsize=(11, height), dpi=100)
    FigureCanvasAgg(fig)
    axes = fig.subplots(len(PANELS), 1, sharex=True)
    fig.subplots_adjust(left=0.09, right=0.98, bottom=0.6 / height, top=1 - top_in / height,
                        hspace=0.12)
    handles = []
    ranges = {key: [math.inf, -math.inf] for key, _ in PANELS}
    for body, colour in zip(bodies, colours(len(bodies))):
        plotted, _ = series(body)
        for ax, (key, _) in zip(axes, PANELS):
            t, v = plotted[key]
            line, = ax.plot(t, v, color=colour, linewidth=1.2, label=body.label)
            seen = finite(v)
            if seen:
                ranges[key] = [min(ranges[key][0], min(seen)), max(ranges[key][1], max(seen))]
        handles.append(line)
    for ax, (key, label) in zip(axes, PANELS):
        ax.set_ylabel(label, fontsize=9)
        ax.grid(True, color="0.88", linewidth=0.7)
        ax.tick_params(labelsize=8)
        # A zero line where the values cross zero; elsewhere it would pull 0 into view and
        # flatten, say, a force that is mostly buoyancy.
        if key in ("heave", "fx", "fy", "fz") and ranges[key][0] <= 0.0 <= ranges[key][1]:
            ax.axhline(0.0, color="0.55", linewidth=0.8, zorder=0)
        ax.yaxis.set_label_coords(-0.065, 0.5)
    axes[-1].set_xlabel("time (s)")
    fig.suptitle(title, y=1 - 0.2 / height, fontsize=12)
    fig.legend(handles, [b.label for b in bodies], loc="upper center", ncol=ncol, fontsize=9,
               frameon=False, bbox_to_anchor=(0.5, 1 - 0.55 / height))
    return fig


def write_png(fig, out):
    """fig to out through a temporary name beside it, renamed when complete."""
    folder = os.path.dirname(os.path.abspath(out))
    fd, partial = tempfile.mkstemp(prefix="." + os.path.basename(out) + ".", suffix=".partial",
                                   dir=folder)
    try:
        with os.fdopen(fd, "wb") as f:
            fig.savefig(f, format="png")
        os.chmod(partial, 0o666 & ~current_umask())
        os.replace(partial, out)
    except BaseException:
        if os.path.exists(partial):
            os.remove(partial)
        raise


def current_umask():
    mask = os.umask(0)
    os.umask(mask)
    return mask


def check_output(out, csv_path):
    folder = os.path.dirname(os.path.abspath(out))
    if os.path.isdir(out):
        raise BadInput("%s is a folder; give the PNG's file name (-o OUT.png)" % out)
    if not os.path.isdir(folder):
        raise BadInput("cannot write %s: the folder %s does not exist" % (out, folder))
    if not os.access(folder, os.W_OK):
        raise BadInput("cannot write %s: the folder %s is not writable" % (out, folder))
    if os.path.exists(out) and os.path.samefile(out, csv_path):
        raise BadInput("%s: the output is the CSV itself; give another -o" % out)


def say_no_matplotlib(prog):
    """What a tool says where this Python has no matplotlib (it then exits 3)."""
    print("%s: needs matplotlib (Debian: apt-get install python3-matplotlib)" % prog, file=sys.stderr)
    system = "/usr/bin/python3"
    if os.path.exists(system) and os.path.realpath(sys.executable) != os.path.realpath(system):
        print("%s: (this Python is %s; the Debian package serves %s: try %s %s)"
              % (prog, sys.executable, system, system, shlex.join(sys.argv)), file=sys.stderr)


def import_matplotlib():
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.figure  # noqa: F401
        import matplotlib.backends.backend_agg  # noqa: F401
    except ImportError:
        return False
    return True


def parse_args(argv):
    ap = argparse.ArgumentParser(
        prog="plot-bodies.py",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="""\
Plot a run's rigid bodies over time (the engine's DIR/bodies.csv) to a PNG:
stacked panels sharing the time axis, one colour a body, a legend naming them:
  heave        z of the centre of mass minus its first value (m; vertical is z)
  roll, pitch, yaw  degrees, as logged (a wrap through +-180 breaks the line)
  speed        |v| of the centre of mass (m/s)
  Fx, Fy, Fz   the fluid's force on the body (N)
The title names the CSV; a line a body (rows, time span, heave range, largest
speed) is printed.""",
        epilog="""\
exit status:
  0  done
  2  bad input or arguments; the message names the file and what was wrong
     (no such file, a column the header lacks, a non-numeric value with its
     line and column, no rows, an unknown --bodies name, an unwritable output)
  3  no matplotlib (Debian: apt-get install python3-matplotlib)
The PNG is written to a temporary name beside OUT and renamed when complete,
so a failed run leaves no half-written PNG.

example:
  tools/plot-bodies.py out/boat/bodies.csv --bodies hull,buoy -o boat.png""")
    ap.add_argument("csv", metavar="DIR/bodies.csv", help="the rigid-body log a run wrote")
    ap.add_argument("-o", "--output", metavar="OUT.png",
                    help="the PNG to write (default: bodies.png next to the CSV)")
    ap.add_argument("--bodies", metavar="NAME,...",
                    help="plot only these bodies, by name, comma-separated (default: all)")
    return ap.parse_args(argv)


def main(argv=None):
    a = parse_args(argv)
    out = a.output or os.path.join(os.path.dirname(a.csv), "bodies.png")
    try:
        bodies = read_bodies(a.csv)
        if a.bodies is not None:
            bodies = pick(bodies, a.bodies, a.csv)
        check_output(out, a.csv)
    except BadInput as e:
        print("%s: %s" % (PROG, e), file=sys.stderr)
        return 2
    if not import_matplotlib():
        say_no_matplotlib(PROG)
        return 3
    steps = len({r[0] for b in bodies for r in b.rows})
    title = "%s: %d bod%s, %d steps" % (a.csv, len(bodies), "y" if len(bodies) == 1 else "ies", steps)
    for b in bodies:
        print("%s: %s" % (PROG, summary(b, series(b)[1])))
    try:
        write_png(draw(bodies, title), out)
    except OSError as e:
        print("%s: cannot write %s: %s" % (PROG, out, e.strerror or e), file=sys.stderr)
        return 2
    print("%s: wrote %s" % (PROG, out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
