"""The tables of the report, from the runs' folders and status files, beside the paper's numbers,
each also written as a CSV under OUT/tables/. A row of a run that failed or whose method the
binary lacks keeps its place and says so, with empty numbers."""
import csv
import math
import os

from . import measure, paper, plan, runner


def write_csv(path, header, rows):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        for r in rows:
            w.writerow(["" if v is None else (f"{v:.6g}" if isinstance(v, float) else v) for v in r])
    return path


def run_state(ctx, case):
    """(status dict, summary or None): the summary only of a run that made rows."""
    status = runner.read_status(ctx, case)
    folder = os.path.join(ctx.runs, case.name)
    s = measure.summary(folder) if status.get("status") in (runner.OK, runner.FAILED) else None
    return status, s


def reference_iterations(method, eta):
    """The (density, velocity, total) iterations to set beside ours, and whose they are: the
    paper's Table 1, or for DFSPH (not in the paper's table) SPlisHSPlasH's at 0.01 %."""
    if method in paper.TABLE1:
        return paper.TABLE1[method][paper.TABLE1_ETAS.index(eta)], "paper"
    if method == "dfsph" and eta == "1e-4":
        d, v = paper.SPLISHSPLASH_DFSPH
        return (d, v, d + v), "SPlisHSPlasH 2.16 DFSPH, 2-core CPU (shared/DESIGN.md)"
    return (None, None, None), ""


def table1(ctx, mode):
    """Rows: eta, method, status, steps, finished, density, velocity, total, the reference's three
    and its source, density ours / reference, rho_max, mean error, steps at cap."""
    rows = []
    for case in plan.table1_cases(mode):
        eta = case.sets[0].split("=")[1]
        status, s = run_state(ctx, case)
        (pd, pv, pt), source = reference_iterations(case.method, eta)
        if s:
            d, v = s["density_iterations"], s["velocity_iterations"]
            rows.append([eta, case.method, status["status"], s["steps"], s["finished"], d, v, d + v, pd, pv, pt, source,
                         d / pd if pd else None, s["density_max"], s["density_error_mean"], s["steps_at_cap"],
                         s["velocity_single_share"], s["divergence_error_max"]])
        else:
            rows.append([eta, case.method, status["status"], 0, False] + [None] * 3 + [pd, pv, pt, source] + [None] * 6)
    header = ["eta", "method", "status", "steps", "finished", "density_iterations", "velocity_iterations",
              "total_iterations", "ref_density", "ref_velocity", "ref_total", "ref_source", "density_ours_over_ref",
              "density_max", "density_error_mean", "steps_at_cap", "share_of_steps_with_one_velocity_iteration",
              "divergence_error_max"]
    write_csv(os.path.join(ctx.out, "tables", "table1.csv"), header, rows)
    return header, rows


def table2(ctx, mode):
    """Rows: scene, particles, method, status, steps, ms_density, the paper's ms, the speed-up
    (paper / ours), density iterations, rho_max."""
    rows = []
    for case in plan.table2_cases(mode):
        size = case.scene.rsplit("_", 1)[1]
        status, s = run_state(ctx, case)
        theirs = paper.TABLE2[size][paper.TABLE2_METHODS.index(case.method)]
        if s:
            rows.append([size, s["fluid_particles"], case.method, status["status"], s["steps"], s["ms_density"], theirs,
                         theirs / s["ms_density"] if s["ms_density"] > 0 else None, s["density_iterations"],
                         s["density_max"]])
        else:
            rows.append([size, None, case.method, status["status"], 0, None, theirs, None, None, None])
    header = ["scene", "fluid_particles", "method", "status", "steps", "ms_density", "paper_ms_density",
              "speedup_over_paper", "density_iterations", "density_max"]
    write_csv(os.path.join(ctx.out, "tables", "table2.csv"), header, rows)
    return header, rows


def fig5_series(ctx, mode):
    """{method: (time, rho_max, mean error)} of the Table 1 runs at 0.01 % that made rows; also
    written as OUT/tables/fig5.csv, a row a step."""
    series, rows = {}, []
    for case in plan.table1_cases(mode):
        if case.sets[0] != "solver.density_error=1e-4" or case.method not in paper.FIG5_METHODS + ("dfsph",):
            continue
        m = measure.read_metrics(os.path.join(ctx.runs, case.name))
        if not m or m["steps"] == 0:
            continue
        c = m["columns"]
        series[case.method] = (c["time"], c["density_max"], c["density_error_mean"])
        rows += [[case.method, int(st), t, dm, de] for st, t, dm, de in
                 zip(c["step"], c["time"], c["density_max"], c["density_error_mean"])]
    write_csv(os.path.join(ctx.out, "tables", "fig5.csv"), ["method", "step", "time", "density_max",
                                                             "density_error_mean"], rows)
    return series


def fig6_series(ctx, mode):
    series = {}
    for case in plan.table2_cases(mode):
        m = measure.read_metrics(os.path.join(ctx.runs, case.name))
        if m and m["steps"]:
            label = paper.TABLE2_COUNTS[case.scene.rsplit("_", 1)[1]] + " particles"
            series.setdefault(label, {})[case.method] = (m["columns"]["time"], m["columns"]["ms_density"])
    return series


def fig7_points(rows):
    """Ours and the paper's (particles, ms) per method from Table 2's rows."""
    ours, theirs = {}, {}
    for size, particles, method, _, _, ms, paper_ms, *_ in rows:
        theirs.setdefault(method, []).append((paper.TABLE2_PARTICLES[size], paper_ms))
        if ms is not None and particles:
            ours.setdefault(method, []).append((particles, ms))
    return ours, theirs


def validation(ctx, mode, experiments):
    """{method: rows (t, T, Z, tau, H)} of the validation runs, and the deviations from each
    experiment: rows (method, dataset, quantity, mean |difference|, points compared). The series
    of a run are measured once from its particle files into surge.csv, which the report reads
    afterwards."""
    series, deviations, csv_rows = {}, [], []
    for case in plan.validation_cases(mode):
        status = runner.read_status(ctx, case)
        rows = measure.read_surge_csv(os.path.join(ctx.runs, case.name, "surge.csv"))
        if status.get("status") != runner.OK or not rows:
            continue
        series[case.method] = rows
        csv_rows += [[case.method, *r] for r in rows]
        _, T, Z, tau, H = (list(x) for x in zip(*rows))
        for (dataset, quantity), (x, y) in sorted(experiments.items()):
            ox, oy = (T, Z) if quantity == "front" else (tau, H)
            dev, signed, n = measure.deviation(measure.np.array(ox), measure.np.array(oy), x, y)
            deviations.append([case.method, dataset, quantity, dev, signed, n])
    write_csv(os.path.join(ctx.out, "tables", "validation.csv"), ["method", "t", "T", "Z", "tau", "H"], csv_rows)
    write_csv(os.path.join(ctx.out, "tables", "validation_deviation.csv"),
              ["method", "dataset", "quantity", "mean_abs_difference", "mean_difference", "points"], deviations)
    return series, deviations


def measure_validation_run(ctx, case):
    """After a validation run: its front and column series into surge.csv, then its particle
    files deleted (they are tens of MB a run and nothing else reads them)."""
    folder = os.path.join(ctx.runs, case.name)
    radius = measure.fluid_radius(folder, case.radius or 0.02)
    rows = measure.surge_series(folder, radius, plan.VALIDATION_A, plan.VALIDATION_N2)
    measure.write_surge_csv(os.path.join(folder, "surge.csv"), rows)
    for _, path in measure.vtk_files(folder):
        os.remove(path)
    return rows


def finite(v):
    return v is not None and isinstance(v, (int, float)) and math.isfinite(v)
