"""Numbers from a run's files: the step metrics (metrics.csv), the particle positions (the legacy
VTK files of --vtk-every) and the frames (frames.csv), and the dam-break front and column height
that the validation compares with experiment."""
import csv
import glob
import json
import math
import os
import re

import numpy as np

G = 9.81
# solver.max_density_iterations (and max_velocity_iterations) of every shipped scene: a step whose
# solve stopped here did not meet its criterion.
ITERATION_CAP = 100


def read_metrics(folder):
    """The columns of a run's metrics.csv as float arrays, and whether the run finished (a run that
    stopped leaves metrics.csv.partial). None when there is neither."""
    for name, finished in (("metrics.csv", True), ("metrics.csv.partial", False)):
        path = os.path.join(folder, name)
        if os.path.exists(path):
            break
    else:
        return None
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    cols = {key: np.array([float(r[key]) for r in rows]) for key in (rows[0].keys() if rows else ())}
    return {"columns": cols, "finished": finished, "steps": len(rows), "path": path}


def read_run_json(folder):
    try:
        with open(os.path.join(folder, "run.json")) as f:
            return json.load(f)
    except (OSError, ValueError):
        return {}


def summary(folder):
    """The means over a run's steps that the tables print; None for a run with no rows."""
    m = read_metrics(folder)
    if not m or m["steps"] == 0:
        return None
    c = m["columns"]
    substeps = c.get("substeps", np.ones(m["steps"]))
    info = read_run_json(folder)
    return {
        "steps": m["steps"],
        "finished": m["finished"],
        "density_iterations": float(c["density_iterations"].mean()),
        "velocity_iterations": float(c["velocity_iterations"].mean()),
        "ms_density": float(c["ms_density"].mean()),
        "ms_total": float(c["ms_total"].mean()),
        "density_max": float(c["density_max"].max()),
        "density_error_mean": float(c["density_error_mean"].mean()),
        "steps_at_cap": int((c["density_iterations"] >= ITERATION_CAP * substeps).sum()),
        "substeps_mean": float(substeps.mean()),
        "fluid_particles": info.get("fluid_particles"),
        # The velocity solver's first measurement already within eta_v: it stops at its minimum.
        "velocity_single_share": float((c["velocity_iterations"] == 1).mean()),
        "divergence_error_max": float(np.nanmax(c["divergence_error"])) if np.isfinite(c["divergence_error"]).any()
        else None,
    }


def value_at(folder, column, t):
    """A metrics column at the step nearest simulated time t, or None."""
    m = read_metrics(folder)
    if not m or m["steps"] == 0:
        return None
    i = int(np.argmin(np.abs(m["columns"]["time"] - t)))
    return float(m["columns"][column][i])


# ---------------------------------------------------------------------------------------------
# Particle positions.

def read_vtk_points(path):
    """The POINTS of a legacy binary VTK file as written by host/io/vtk_writer.cpp: n big-endian
    float32 triples after the line "POINTS n float"."""
    with open(path, "rb") as f:
        data = f.read()
    m = re.search(rb"POINTS (\d+) float\n", data)
    if not m:
        raise ValueError(f"{path}: no 'POINTS n float' line (not a dfpbf VTK file)")
    n = int(m.group(1))
    return np.frombuffer(data, dtype=">f4", count=3 * n, offset=m.end()).reshape(n, 3).astype(np.float64)


def vtk_files(folder):
    """(step, path) of every particle file of a run, in step order."""
    out = []
    for path in glob.glob(os.path.join(folder, "vtk", "particles_*.vtk")):
        m = re.search(r"particles_(\d+)\.vtk$", path)
        if m:
            out.append((int(m.group(1)), path))
    return sorted(out)


def step_times(folder):
    """Simulated time of each step (step 0 at t = 0), from metrics.csv."""
    m = read_metrics(folder)
    times = {0: 0.0}
    if m:
        for s, t in zip(m["columns"]["step"], m["columns"]["time"]):
            times[int(s)] = float(t)
    return times


# The two or three particles furthest out are skipped: a droplet thrown ahead of the surge is
# not its front (the experiments read the front off photographs of the continuous sheet).
STRAY_PARTICLES = 2


def front_and_height(points, radius, wall_x=0.0, floor_z=0.0):
    """The surge front (furthest x of the fluid from the wall, a particle's centre plus its
    radius) and the residual column (highest z of the layer of fluid at the wall: the particles
    within 2 radii of the one nearest the wall; the lattice starts a spacing from the wall, so
    a fixed distance from the wall itself could miss it) of one state, in m."""
    x = np.sort(points[:, 0])
    k = min(STRAY_PARTICLES, len(x) - 1)
    front = x[-1 - k] + radius - wall_x
    wall_layer = points[points[:, 0] < x[0] + 2.0 * radius]
    height = wall_layer[:, 2].max() + radius - floor_z
    return front, height


def surge_series(folder, radius, a, n2):
    """Rows (t, T, Z, tau, H) of a validation run from its particle files: Z = z/a against
    T = n t sqrt(g/a), H = h/(n^2 a) against tau = t sqrt(g/a) (Martin & Moyce's form)."""
    times = step_times(folder)
    rows = []
    for step, path in vtk_files(folder):
        if step not in times:
            continue
        t = times[step]
        z, h = front_and_height(read_vtk_points(path), radius)
        tau = t * math.sqrt(G / a)
        rows.append((t, math.sqrt(n2) * tau, z / a, tau, h / (n2 * a)))
    return rows


def write_surge_csv(path, rows):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["t", "T", "Z", "tau", "H"])
        w.writerows([[f"{v:.6g}" for v in r] for r in rows])


def read_surge_csv(path):
    try:
        with open(path, newline="") as f:
            return [tuple(float(v) for v in r.values()) for r in csv.DictReader(f)]
    except OSError:
        return []


def read_experiments(path):
    """The experimental points: {(dataset, quantity): (x array, y array)}; '#' lines are the file's
    notes (its sources)."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    out = {}
    for r in rows:
        out.setdefault((r["dataset"], r["quantity"]), []).append((float(r["x"]), float(r["y"])))
    return {k: (np.array([p[0] for p in v]), np.array([p[1] for p in v])) for k, v in out.items()}


def deviation(ours_x, ours_y, exp_x, exp_y):
    """(mean |ours - experiment|, mean (ours - experiment), points) at the experiment's abscissae
    that our run covers (ours interpolated linearly); Nones and 0 where it covers none."""
    if len(ours_x) < 2:
        return None, None, 0
    inside = (exp_x >= ours_x.min()) & (exp_x <= ours_x.max())
    if not inside.any():
        return None, None, 0
    diff = np.interp(exp_x[inside], ours_x, ours_y) - exp_y[inside]
    return float(np.abs(diff).mean()), float(diff.mean()), int(inside.sum())


# ---------------------------------------------------------------------------------------------
# Frames.

def frame_at(folder, t):
    """The frame PNG of a run nearest to simulated time t (frames.csv says each frame's time), or
    None when the run wrote none within half a frame of t."""
    for name in ("frames.csv", "frames.csv.partial"):
        path = os.path.join(folder, name)
        if os.path.exists(path):
            break
    else:
        return None
    with open(path, newline="") as f:
        rows = [(abs(float(r["time"]) - t), int(r["frame"]), float(r["time"])) for r in csv.DictReader(f)]
    if len(rows) < 2:
        return None
    spacing = abs(rows[1][2] - rows[0][2])
    best = min(rows)
    png = os.path.join(folder, "frames", f"frame_{best[1]:05d}.png")
    return png if best[0] <= 0.5 * spacing + 1e-9 and os.path.exists(png) else None


def fluid_radius(folder, default):
    """The particle radius a run used, from the first line of its log ("r = 0.03 m")."""
    log = folder + ".log"
    try:
        with open(log) as f:
            m = re.search(r"\br = ([0-9.eE+-]+) m", f.read())
            if m:
                return float(m.group(1))
    except OSError:
        pass
    return default
