#!/usr/bin/env python3
"""The paper's tables and figures from our own runs, in one command (issue 18).

    tools/reproduce.py [--quick | --smallest] [--bin PATH] [--backend cpu|cuda] [--out DIR]
                       [--report PATH] [--parts LIST] [--report-only] [--check]

Runs the shipped scenes (scenes/) with the engine and writes, under --out (default
bench/out/reproduce): runs/<name>/ (each run's folder, log and status), tables/*.csv and
figures/*.png; then the report (default docs/REPRODUCTION.md; with --smallest OUT/REPRODUCTION.md),
with copies of the figures and CSVs in the folder beside it named after it (docs/reproduction/):
  Table 1 (iterations of PBF, DFPBF, rDFPBF, DFSPH on the 34.8k dam break at eta = 0.01 % and
  0.001 %), Figure 5 (the density of every step), Table 2 and Figures 6-7 (the density solver's
  time at 19.3k-73.4k particles, and the speed-up over the paper's figures), Figure 8 (the 67.1k
  dam break at 1.00, 2.25, 3.00 s for each method, one image), Figures 9, 11, 13 (frames of the
  wind, lighthouse and lifebuoy scenes at the paper's instants, and their videos) and a
  validation of the dam-break front and column against Martin & Moyce (1952) and Koshizuka &
  Oka (1996).

Modes: the default (full) runs every scene as shipped, for the GPU machine (--backend cuda) or a
workstation; --quick shortens and coarsens it to finish within 20 minutes on a 2-core CPU (the
report lists what it changes); --smallest is its smallest case, for CI (about 2 minutes).
--parts table1,table2,validation,fig8,fig9,fig11,fig13 limits the runs (Figure 5 comes with
table1). --report-only remakes the tables, plots and report from the runs already in --out (for
example where matplotlib is, after a GPU run without it; --prune-frames there first deletes the
frames no figure shows, so that few files come back). --check runs tools/check-reproduction.py
on the result and exits with its status.

A failed run is reported (its scene, method and the end of its log) and marked in the report;
the tool goes on. A method the binary lacks is marked "not available in this binary".
Exit status: 0 done (even with failed runs: the report says which), 2 bad arguments or no binary,
and with --check the checker's status.
"""
import argparse
import datetime
import json
import os
import shutil
import subprocess
import sys
import time

TOOLS = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(TOOLS)
SYSTEM_PYTHON = "/usr/bin/python3"


def ensure_numpy():
    """numpy (and matplotlib, for the plots) are Debian packages for /usr/bin/python3, which need
    not be the python3 first on the PATH (pyenv): start again under it when this one lacks them."""
    try:
        import numpy  # noqa: F401
        return
    except ImportError:
        pass
    if os.path.exists(SYSTEM_PYTHON) and os.path.realpath(sys.executable) != os.path.realpath(SYSTEM_PYTHON) \
            and not os.environ.get("DFPBF_REPRODUCE_REEXEC"):
        os.environ["DFPBF_REPRODUCE_REEXEC"] = "1"
        os.execv(SYSTEM_PYTHON, [SYSTEM_PYTHON] + sys.argv)
    sys.exit("reproduce: needs numpy (Debian: apt-get install python3-numpy python3-matplotlib)")


ensure_numpy()
sys.path.insert(0, TOOLS)
from reproduction import figures, measure, plan, report, runner, tables  # noqa: E402

EXPERIMENTS = os.path.join(TOOLS, "reproduction", "dam_break_experiments.csv")
MARKER = ".made-by-reproduce"  # in the report's asset folder: the tool may empty that folder


def parse_args(argv):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    size = ap.add_mutually_exclusive_group()
    size.add_argument("--quick", action="store_true", help="within 20 minutes on a 2-core CPU")
    size.add_argument("--smallest", action="store_true", help="the quick mode's smallest case (CI)")
    ap.add_argument("--bin", default="build/dfpbf", help="the engine (default build/dfpbf, else build-cpu/dfpbf)")
    ap.add_argument("--backend", choices=("cpu", "cuda"), default="cpu")
    ap.add_argument("--out", default="bench/out/reproduce", help="runs, tables and figures")
    ap.add_argument("--report", default=None, help="the markdown report (default docs/REPRODUCTION.md)")
    ap.add_argument("--parts", default=",".join(plan.PARTS), help="which parts to run (comma-separated)")
    ap.add_argument("--report-only", action="store_true", help="no runs: remake the report from --out")
    ap.add_argument("--check", action="store_true", help="check the result (tools/check-reproduction.py)")
    ap.add_argument("--prune-frames", action="store_true",
                    help="afterwards delete every frame but those the figures show (the videos stay)")
    a = ap.parse_args(argv)
    a.mode = plan.MODES["quick" if a.quick else "smallest" if a.smallest else "full"]
    a.parts = tuple(p.strip() for p in a.parts.split(",") if p.strip())
    unknown = [p for p in a.parts if p not in plan.PARTS]
    if unknown:
        ap.error(f"unknown part(s) {', '.join(unknown)}; the parts are {', '.join(plan.PARTS)}")
    a.out = os.path.abspath(a.out)
    if a.report is None:
        a.report = os.path.join(a.out, "REPRODUCTION.md") if a.smallest else os.path.join(REPO, "docs", "REPRODUCTION.md")
    a.report = os.path.abspath(a.report)
    a.bin = find_binary(a.bin, ap, a.report_only)
    return a


def find_binary(path, ap, report_only):
    """--bin as given, relative to the current folder or to the repository; build/dfpbf falls back
    to build-cpu/dfpbf (the CPU-only build's folder)."""
    candidates = [path, os.path.join(REPO, path)]
    if path == "build/dfpbf":
        candidates.append(os.path.join(REPO, "build-cpu", "dfpbf"))
    for c in candidates:
        if os.path.isfile(c) and os.access(c, os.X_OK):
            return os.path.abspath(c)
    if report_only:
        return os.path.abspath(path)
    ap.exit(2, f"reproduce: {path} is not an executable dfpbf (build it with tools/build.sh, or give --bin)\n")


def invocation(a):
    """The command line the report prints, paths relative to the repository where they can be."""
    def rel(p):
        r = os.path.relpath(p, REPO)
        return p if r.startswith("..") else r
    parts = ["tools/reproduce.py"] + ([f"--{a.mode.name}"] if a.mode.name != "full" else [])
    parts += ["--bin", rel(a.bin), "--backend", a.backend]
    if rel(a.out) != "bench/out/reproduce":
        parts += ["--out", rel(a.out)]
    if a.parts != plan.PARTS:
        parts += ["--parts", ",".join(a.parts)]
    return " ".join(parts)


# ---------------------------------------------------------------------------------------------
# The runs.

def run_all(ctx, cases):
    """Every case in turn, one line of progress each; a failure is said at once with its log's
    end, and the next case runs."""
    statuses = []
    for i, case in enumerate(cases, 1):
        print(f"[{i}/{len(cases)}] {case.name} ...", end=" ", flush=True)
        status = runner.run_case(case, ctx)
        if status["status"] == runner.OK and case.part == "validation":
            rows = tables.measure_validation_run(ctx, case)
            status["message"] = f"{len(rows)} front/column samples"
        print(f"{status['status']} ({status.get('wall_s', 0):.1f} s) {status.get('message', '')}", flush=True)
        if status["status"] == runner.FAILED:
            method = case.method or "the scene's own"
            print(f"  {case.name} ({case.scene}, method {method}) failed; its log ends:",
                  *("    " + line for line in status["tail"]), sep="\n", file=sys.stderr)
        statuses.append(status)
    return statuses


def ensure_video(ctx, case):
    """The run writes video.mp4 where ffmpeg is; elsewhere (the GPU machine) tools/make-video.py
    makes it with OpenCV. Returns the video's path or None."""
    folder = os.path.join(ctx.runs, case.name)
    video = os.path.join(folder, "video.mp4")
    if not os.path.exists(video) and os.path.isdir(os.path.join(folder, "frames")):
        subprocess.run([sys.executable, os.path.join(TOOLS, "make-video.py"), os.path.join(folder, "frames"), video,
                        "--fps", str(plan.FPS)], capture_output=True, text=True)
    return video if os.path.exists(video) else None


# ---------------------------------------------------------------------------------------------
# Tables, plots, report.

class Assets:
    """Where the figures and CSVs go: OUT/figures, OUT/tables, and copies beside the report."""

    def __init__(self, out, report_path, plots):
        self.out = out
        stem = os.path.splitext(os.path.basename(report_path))[0].lower()
        self.folder = os.path.join(os.path.dirname(report_path), stem)
        self.rel = os.path.basename(self.folder)
        self.plots = plots
        self.made = []
        self.frames = []  # the frame PNGs the grids show

    def figure(self, name, title, draw, *data):
        """Draws OUT/figures/NAME with draw(*data, path, title) when matplotlib is here; returns
        the path relative to the report, or None."""
        if not self.plots:
            return None
        path = os.path.join(self.out, "figures", name)
        try:
            draw(*data, path, title)
        except Exception as e:  # a plot that cannot be drawn must not lose the report
            print(f"reproduce: {name}: could not plot ({e})", file=sys.stderr)
            return None
        self.made.append(path)
        return f"{self.rel}/{name}"

    def publish(self):
        """Copies the figures and tables into the report's folder, emptied first if the tool
        made it (its marker file), so that no figure of an earlier mode stays behind."""
        if os.path.exists(os.path.join(self.folder, MARKER)):
            shutil.rmtree(self.folder)
        os.makedirs(self.folder, exist_ok=True)
        open(os.path.join(self.folder, MARKER), "w").close()
        tables_dir = os.path.join(self.out, "tables")
        files = self.made + [os.path.join(tables_dir, f) for f in sorted(os.listdir(tables_dir)) if f.endswith(".csv")] \
            if os.path.isdir(tables_dir) else self.made
        for f in files:
            shutil.copy(f, self.folder)


def table_sections(a, ctx, assets, made_by, where):
    sections = []
    if "table1" in a.parts:
        _, rows1 = tables.table1(ctx, a.mode)
        sections.append(report.table1_section(rows1, a.mode, made_by))
        series = tables.fig5_series(ctx, a.mode)
        png = assets.figure("fig5.png", f"Figure 5: 34.8k dam break, η = 0.01 % ({a.mode.name} mode)",
                            figures.fig5, series)
        sections.append(report.fig5_section(png, series, a.mode, made_by))
    if "table2" in a.parts:
        _, rows2 = tables.table2(ctx, a.mode)
        fig6 = assets.figure("fig6.png", "Figure 6: density-solver time of every step, η = 0.01 %",
                             figures.fig6, tables.fig6_series(ctx, a.mode))
        ours, theirs = tables.fig7_points(rows2)
        fig7 = assets.figure("fig7.png", f"Figure 7: mean density-solver time a step, ours ({a.backend} backend, "
                             f"{a.mode.name} mode) and the paper's (its CPU)",
                             figures.fig7, ours, theirs)
        pngs = [(p, alt) for p, alt in ((fig6, "Figure 6"), (fig7, "Figure 7")) if p]
        sections.append(report.table2_section(rows2, pngs, a.mode, made_by, where))
    return sections


def validation_sections(a, ctx, assets, made_by):
    if "validation" not in a.parts:
        return []
    experiments = measure.read_experiments(EXPERIMENTS)
    series, deviations = tables.validation(ctx, a.mode, experiments)
    png = assets.figure("validation.png", f"dam break, n² = {plan.VALIDATION_N2}, a = {plan.VALIDATION_A} m "
                        f"({a.mode.name} mode)", figures.validation, series, experiments)
    return [report.validation_section(png, deviations, series, a.mode, made_by, experiments)]


def frame_sections(a, ctx, assets, made_by):
    sections = []
    for fig in plan.frame_figures(a.mode):
        if fig.part not in a.parts:
            continue
        grid, missing, videos, speeds = [], [], [], []
        for row_label, case in fig.rows:
            folder = os.path.join(ctx.runs, case.name)
            pngs = [measure.frame_at(folder, t) for t in fig.instants]
            if runner.read_status(ctx, case).get("status") == runner.OK:
                speeds.append((row_label, [measure.value_at(folder, "velocity_max", t) for t in fig.instants]))
            assets.frames += [p for p in pngs if p]
            missing += [f"{row_label} at {t:g} s ({runner.read_status(ctx, case).get('status')})"
                        for t, p in zip(fig.instants, pngs) if not p]
            grid.append((row_label, pngs))
            if fig.part != "fig8":
                video = ensure_video(ctx, case)
                if video:
                    videos.append(os.path.relpath(video, REPO) if video.startswith(REPO) else video)
        png = assets.figure(f"{fig.part}.png", f"{fig.title} ({a.mode.name} mode)", figures.frame_grid, grid,
                            fig.instants)
        sections.append(report.frames_section(fig, png, missing, videos, speeds, made_by, a.mode))
    return sections


def previous_manifest(out):
    try:
        with open(os.path.join(out, "manifest.json")) as f:
            return json.load(f)
    except (OSError, ValueError):
        return {}


def write_manifest(a, assets, statuses, facts):
    """OUT/manifest.json: what this command made, for tools/check-reproduction.py, and the facts
    of the runs, for a later --report-only."""
    tables_dir = os.path.join(a.out, "tables")
    manifest = {"mode": a.mode.name, "parts": list(a.parts), "report": a.report, "figures": assets.made,
                "plots": assets.plots, "frames": assets.frames,
                "tables": sorted(os.path.join(tables_dir, f) for f in os.listdir(tables_dir))
                if os.path.isdir(tables_dir) else [],
                "runs": {s["name"]: s.get("status", "not run") for s in statuses}, "facts": facts}
    with open(os.path.join(a.out, "manifest.json"), "w") as f:
        json.dump(manifest, f, indent=1)


def run_facts(a, wall_s):
    """When, where and with what the runs were made: the report's header. Taken when the runs
    end (a --report-only reads them back from the manifest)."""
    return {"date": a.date, "wall_min": wall_s / 60,
            "load": f"{a.load_at_start:.1f} at the start, {os.getloadavg()[0]:.1f} at the end",
            "commit": runner.git_commit(REPO), "binary": os.path.relpath(a.bin, REPO) if a.bin.startswith(REPO) else a.bin,
            "backend": a.backend, "machine": runner.machine(a.backend)}


def make_report(a, ctx, statuses, facts):
    plots = figures.available()
    assets = Assets(a.out, a.report, plots)
    report.CSV_PREFIX = assets.rel + "/"
    made_by = invocation(a)
    info = dict(facts, command=made_by, out=os.path.relpath(a.out, REPO) if a.out.startswith(REPO) else a.out,
                no_plots="" if plots else "matplotlib is not installed for this Python (Debian: python3-matplotlib); "
                "the CSVs are made; run this command again with --report-only where it is.")
    body = table_sections(a, ctx, assets, made_by, facts["machine"]) + frame_sections(a, ctx, assets, made_by) \
        + validation_sections(a, ctx, assets, made_by)
    sections = [report.header(info, a.mode, statuses)] + body + [report.differences_section(a.mode),
                                                                 report.failures_section(statuses),
                                                                 report.runs_section(statuses)]
    assets.publish()
    report.write(a.report, sections)
    write_manifest(a, assets, statuses, facts)
    print(f"report: {a.report} (figures and CSVs in {assets.folder})")
    if a.prune_frames:
        prune_frames(ctx, assets.frames)


def prune_frames(ctx, keep):
    """Deletes the runs' frames that no figure shows: the GPU machine returns few files, and
    --report-only can remake the grids from the frames kept."""
    keep = set(keep)
    for root, _, files in os.walk(ctx.runs):
        if os.path.basename(root) == "frames":
            for f in files:
                if os.path.join(root, f) not in keep:
                    os.remove(os.path.join(root, f))


def main(argv):
    a = parse_args(argv)
    a.date = datetime.datetime.now().strftime("%Y-%m-%d %H:%M")  # when the runs were made
    a.load_at_start = os.getloadavg()[0]  # the report says how busy the machine was: times depend on it
    ctx = runner.Context(a.bin, a.backend, REPO, a.out, plan.FPS, a.mode.frame_size)
    cases = plan.all_cases(a.mode, a.parts)
    started = time.monotonic()
    if a.report_only:
        statuses = [runner.read_status(ctx, c) for c in cases]
        facts = previous_manifest(a.out).get("facts") or run_facts(a, sum(s.get("wall_s", 0) for s in statuses))
    else:
        print(f"reproduce: {a.mode.name} mode, {len(cases)} runs with {a.bin} ({a.backend}) into {a.out}")
        statuses = run_all(ctx, cases)
        facts = run_facts(a, time.monotonic() - started)
    make_report(a, ctx, statuses, facts)
    if a.check:
        check = [sys.executable, os.path.join(TOOLS, "check-reproduction.py"), a.out]
        return subprocess.run(check).returncode
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
