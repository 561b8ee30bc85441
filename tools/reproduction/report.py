"""docs/REPRODUCTION.md: our numbers beside the paper's, the plots, and in words what agrees and
what does not, with the measurement. Every section names the command that made it."""
import os

from . import measure, paper, plan, runner
from .figures import LABELS

CSV_PREFIX = "reproduction/"  # where the report's CSVs are, relative to it (set by reproduce.py)
SCENE_RADIUS = {"dam_break_67k": 0.02}  # the shipped particle radius of the validation's scene, m


def csv_ref(name):
    return f"`{CSV_PREFIX}{name}`"


def fmt(v, digits=1):
    return "" if v is None else (f"{v:.{digits}f}" if isinstance(v, float) else str(v))


def label(method):
    return LABELS.get(method, method)


def status_word(status):
    return {"ok": "", "failed": "**failed**", "unavailable": "not available in this binary",
            "not run": "not run"}.get(status, status)


def md_table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return lines


def image(rel_path, alt):
    return [f"![{alt}]({rel_path})", ""]


# ---------------------------------------------------------------------------------------------
# Table 1 and Figure 5.

def table1_section(rows, mode, made_by):
    out = ["## Table 1: iterations a step (34.8k dam break, `dam_break_35k`)", "",
           f"Made by `{made_by}`; CSV {csv_ref('table1.csv')}. Mean iterations a step over "
           + ("the whole 3 s run" if not mode.table1_steps else f"the first {mode.table1_steps} steps "
              f"({mode.table1_steps * plan.DT:g} s) of the run")
           + ", Δt = 0.005 s fixed, divergence error 0.1 %. The reference is the paper's Table 1; for "
             "DFSPH, which the paper's table lacks, SPlisHSPlasH's DFSPH on the same scene (shared/DESIGN.md).", ""]
    body = []
    for eta, m, st, steps, fin, d, v, tot, pd, pv, pt, src, ratio, rho, err, cap, *_ in rows:
        if d is None:
            body.append([paper.ETA_NAMES[eta], label(m), status_word(st), "", "", fmt(pd), fmt(pv), fmt(pt), "", "", "", ""])
            continue
        mark = "" if fin else f" (stopped after {steps} steps)"
        body.append([paper.ETA_NAMES[eta], label(m), fmt(d) + mark, fmt(v), fmt(tot), fmt(pd), fmt(pv), fmt(pt),
                     fmt(ratio, 2), fmt(rho, 4), f"{err:.2e}", cap])
    out += md_table(["η", "method", "density (ours)", "velocity (ours)", "total (ours)", "density (ref.)",
                     "velocity (ref.)", "total (ref.)", "density ours/ref.", "ρmax/ρ0", "mean error", "steps at cap"],
                    body)
    out += [""] + table1_observations(rows) + [""]
    return out


def table1_observations(rows):
    """The paper's claims about Table 1, checked against our rows, in words."""
    out = []
    for eta in paper.TABLE1_ETAS:
        got = {r[1]: (r[5], r[6]) for r in rows if r[0] == eta and r[5] is not None}
        k = paper.TABLE1_ETAS.index(eta)
        theirs = {m: paper.TABLE1[m][k] for m in paper.TABLE1}
        name = paper.ETA_NAMES[eta]
        for a, b in (("rdfpbf", "pbf"), ("rdfpbf", "dfpbf"), ("dfpbf", "pbf")):
            if a in got and b in got:
                out.append(f"- η = {name}: {label(a)} needs fewer density iterations than {label(b)} in the paper "
                           f"({theirs[a][0]} against {theirs[b][0]}); here "
                           + ("it does" if got[a][0] < got[b][0] else "it does **not**")
                           + f" ({got[a][0]:.1f} against {got[b][0]:.1f}, "
                           f"{100 * (1 - got[a][0] / got[b][0]):+.0f} % saved; "
                           f"the paper {100 * (1 - theirs[a][0] / theirs[b][0]):+.0f} %).")
        for m in ("dfpbf", "rdfpbf"):
            if m in got:
                out.append(f"- η = {name}: {label(m)}'s velocity solver took {got[m][1]:.1f} iterations a step "
                           f"(the paper {theirs[m][1]}).")
        if "dfsph" in got:
            ref = f" (SPlisHSPlasH {paper.SPLISHSPLASH_DFSPH[0]} + {paper.SPLISHSPLASH_DFSPH[1]})" if eta == "1e-4" else ""
            out.append(f"- η = {name}: DFSPH {got['dfsph'][0]:.1f} density + {got['dfsph'][1]:.1f} divergence "
                       f"iterations a step{ref}.")
    single = [(r[16], r[17]) for r in rows if r[1] in ("dfpbf", "rdfpbf", "dfsph") and r[16] is not None]
    if single:
        low, high = (f"{100 * f(s for s, _ in single):.0f}" for f in (min, max))
        out.append(f"- The velocity (divergence) solvers stopped after their first iteration in "
                   f"{low if low == high else low + '–' + high} % of the steps: the divergence error "
                   f"Δt·mean(max(C^v, 0)) of their last iteration was at most "
                   f"{max(e for _, e in single if e is not None):.2e}, under η_v = 1e-3: the velocity field the "
                   "density solve leaves already meets the divergence criterion. In the paper (1.3 and 1.5 "
                   f"iterations) and in SPlisHSPlasH's DFSPH ({paper.SPLISHSPLASH_DFSPH[1]}) it more often did not; "
                   "why (their measure of the error, their boundary) is not established here.")
    ratios = [r[12] for r in rows if r[12] is not None and r[11] == "paper"]
    if ratios:
        out.append(f"- Our density iterations are {min(ratios):.2f}–{max(ratios):.2f} times the paper's.")
    capped = sum(r[15] for r in rows if r[15])
    out.append(f"- Steps whose density solve stopped at the cap of {measure.ITERATION_CAP} iterations: {capped}.")
    return out


def fig5_section(rel_png, series, mode, made_by):
    out = ["## Figure 5: the density of every step (PBF, DFPBF, rDFPBF; η = 0.01 %)", "",
           f"Made by `{made_by}` from the Table 1 runs at η = 0.01 %; CSV {csv_ref('fig5.csv')} (a row a step)."]
    if rel_png:
        out += ["", *image(rel_png, "Figure 5")]
    else:
        out += ["", "(no plot: see the notes at the top)", ""]
    for m, (t, rho_max, err) in series.items():
        out.append(f"- {label(m)}: largest density {rho_max.max():.4f} ρ0 (at t = {t[rho_max.argmax()]:.3f} s), "
                   f"mean density error {100 * err.mean():.4f} % on average, at most {100 * err.max():.4f} %.")
    out += ["", "The paper plots the mean density itself (Figure 5a); metrics.csv records the solver's mean "
            "density error, the mean of max(ρ/ρ0 − 1, 0) over the fluid, which is what η bounds. Under-dense "
            "particles at the free surface lower a mean density but not this error, so panel (a) compares "
            "shapes, not values, with the paper's. Panel (b), the largest density, is the paper's quantity.", ""]
    return out


# ---------------------------------------------------------------------------------------------
# Table 2, Figures 6 and 7.

def table2_section(rows, rel_pngs, mode, made_by, where):
    out = ["## Table 2 and Figures 6–7: the density solver's time a step", "",
           f"Made by `{made_by}`; CSV {csv_ref('table2.csv')}. Mean of metrics.csv's `ms_density` over "
           + ("the whole 3 s run" if not mode.table2_steps else f"the first {mode.table2_steps} steps")
           + f", η = 0.01 %, Δt = 0.005 s, on {where}. The paper's figures are of its {paper.MACHINE}; the "
             "speed-up is the paper's time over ours.", ""]
    by = {(r[0], r[2]): r for r in rows}
    body = []
    for size in mode.table2_scenes:
        cells, its, per_it, speed = [], [], [], []
        for m in paper.TABLE2_METHODS:
            r = by[(size, m)]
            if r[5] is None:
                cells.append(f"{status_word(r[3])} ({r[6]})")
                its.append("-")
                per_it.append("-")
                speed.append("-")
                continue
            cells.append(f"{r[5]:.2f} ({r[6]})")
            its.append(f"{r[8]:.1f}")
            per_it.append(f"{r[5] / r[8]:.2f}")
            speed.append(f"{r[7]:.1f}×" if r[7] < 10 else f"{r[7]:.0f}×")
        particles = next((by[(size, m)][1] for m in paper.TABLE2_METHODS if by[(size, m)][1]), "")
        body.append([f"{paper.TABLE2_COUNTS[size]} ({particles})", *cells, " / ".join(its), " / ".join(per_it),
                     " / ".join(speed)])
    out += md_table(["particles: paper (ours)", "PBF ms (paper)", "RPBF ms (paper)", "rDFPBF ms (paper)",
                     "density iterations PBF / RPBF / rDFPBF", "ms an iteration", "speed-up PBF / RPBF / rDFPBF"],
                    body)
    out += [""] + table2_observations(by, mode) + [""]
    for rel, alt in rel_pngs:
        out += image(rel, alt)
    return out


def saving(ms, ms_pbf):
    """'saves 12 % of PBF's time', or 'takes 3 % more than PBF' when it was slower."""
    x = 100 * (1 - ms / ms_pbf)
    return f"saves {x:.0f} % of PBF's time" if x >= 0 else f"takes {-x:.0f} % more time than PBF"


def table2_observations(by, mode):
    out = []
    for size in mode.table2_scenes:
        ms = {m: by[(size, m)][5] for m in paper.TABLE2_METHODS}
        if any(v is None for v in ms.values()):
            continue
        theirs = paper.TABLE2[size]
        out.append(f"- {paper.TABLE2_COUNTS[size]}: RPBF {saving(ms['rpbf'], ms['pbf'])} (the paper saves "
                   f"{100 * (1 - theirs[1] / theirs[0]):.0f} %), rDFPBF {saving(ms['rdfpbf'], ms['pbf'])} (the paper "
                   f"{100 * (1 - theirs[2] / theirs[0]):.0f} %).")
    if out:
        out.append("- The times are of single runs on the machine named at the top, at the load average given "
                   "there; on a shared 2-core machine they vary by tens of per cent from run to run. PBF and RPBF "
                   "recompute the constraint gradients' denominator at the current positions in every iteration "
                   "(Macklin & Müller), DFPBF and rDFPBF compute α once a step (the paper's Appendix D): hence "
                   "their cheaper iteration (\"ms an iteration\"), on top of any difference in iterations.")
    return out


# ---------------------------------------------------------------------------------------------
# The frame figures and the validation.

def frames_section(fig, rel_png, missing, videos, speeds, made_by, mode):
    """speeds: [(row label, [largest speed at each instant or None])], from metrics.csv."""
    out = [f"## {fig.title}", "",
           f"Made by `{made_by}`: frames at t = {', '.join(f'{t:g}' for t in fig.instants)} s "
           f"({plan.FPS} frames a simulated second, {mode.frame_size[0]}×{mode.frame_size[1]}), one row a "
           + ("method" if fig.part == "fig8" else "scene") + "; colour is speed (the colour bar is on each frame)."]
    if fig.note:
        out[-1] += f" Note: {fig.note}."
    dropped = [t for t in fig.paper_instants if t not in fig.instants]
    if dropped:
        out[-1] += f" The paper's {', '.join(f'{t:g}' for t in dropped)} s lie beyond this mode's runs."
    out.append("")
    out += image(rel_png, fig.title) if rel_png else ["(no image: see the notes at the top)", ""]
    if missing:
        out += [f"- no frame for {m}" for m in missing] + [""]
    if speeds:
        out += ["The largest particle speed at each instant (m/s, metrics.csv's `velocity_max`):", ""]
        out += md_table(["", *(f"t = {t:g} s" for t in fig.instants)],
                        [[label(r), *(fmt(v, 2) for v in vs)] for r, vs in speeds]) + [""]
    if videos:
        out += ["Videos (in the output folder, not in the repository): " + ", ".join(f"`{v}`" for v in videos), ""]
    return out


# Where the experimental points come from (tools/reproduction/dam_break_experiments.csv says the same).
EXPERIMENT_SOURCES = (
    "Martin & Moyce (1952), Phil. Trans. R. Soc. A 244, 312–324, n² = 2, a = 2.25 in: the front (15 points) "
    "and the column (17 points) of their Tables 2 and 6 as tabulated in the public repository "
    "TormodLandet/Ocellaris, `scripts/plot_dam_break.py` (commit 44fd559f); checked against the independent "
    "digitisation of their Figure 3 in pypr/pysph, `pysph/examples/db_exp_data.py` (commit 43b07665): within "
    "0.07 in Z",
    "Koshizuka & Oka (1996), Nucl. Sci. Eng. 123, 421–434, their experiment (n² = 2): the front (9 points) as "
    "digitised in pypr/pysph, `pysph/examples/db_exp_data.py` (commit 43b07665); no tabulated column height of "
    "theirs was found, so their panel has the front only",
)


def validation_observations(deviations, experiments, series, mode):
    """In words: how far our fronts and columns are from the experiments, beside how far the two
    experiments' fronts are from each other (the scale of agreement to expect)."""
    out = []
    for dataset, quantity, what in (("MM1952", "front", "front"), ("KO1996", "front", "front"),
                                    ("MM1952", "height", "column")):
        rows = [r for r in deviations if r[1] == dataset and r[2] == quantity and r[3] is not None]
        if rows:
            signed = [r[4] for r in rows]
            out.append(f"- {what} against {dataset}: mean difference {min(signed):+.3f} to {max(signed):+.3f} "
                       f"(mean |difference| {min(r[3] for r in rows):.3f} to {max(r[3] for r in rows):.3f}) "
                       "over the methods.")
    mm, ko = experiments.get(("MM1952", "front")), experiments.get(("KO1996", "front"))
    if mm and ko:
        _, spread, n = measure.deviation(ko[0], ko[1], mm[0], mm[1])  # Koshizuka & Oka's minus Martin & Moyce's
        ours = [abs(r[4]) for r in deviations if r[2] == "front" and r[4] is not None]
        if n:
            out.append(f"- The two experiments' fronts differ by {spread:+.3f} on average (Koshizuka & Oka's minus "
                       f"Martin & Moyce's, at the {n} times both cover)"
                       + (": our fronts are further from either than they are from each other." if ours and
                          min(ours) > abs(spread) else "."))
    fronts = [r[4] for r in deviations if r[2] == "front" and r[4] is not None]
    late = late_front_gap(series, mm)
    if fronts and min(fronts) > 0.1 and late:
        radius = mode.validation_radius or SCENE_RADIUS[plan.VALIDATION_SCENE]
        across = int(plan.VALIDATION_A / (2 * radius))
        out.append(f"- Every method's front runs ahead of both experiments. Against Martin & Moyce the lead forms "
                   f"before T = {LATE_T:g} and then stays between {late[0]:+.2f} and {late[1]:+.2f} (all methods, "
                   f"T ≥ {LATE_T:g}). Why is not established here. What "
                   f"differs from the experiments: the resolution (about {across} particles across the column's "
                   "width), our column stands in a 3D box of its own depth (two side walls of the engine's "
                   "boundary), and the experiments released their column by removing a barrier, where ours "
                   "starts at rest.")
    return out + [""] if out else out


LATE_T = 1.2  # the front's lead over Martin & Moyce is formed by then (measured: it grows until about here)


def late_front_gap(series, mm):
    """The smallest and largest (ours - Martin & Moyce) front difference over all methods at the
    experiment's points from T = LATE_T on, or None."""
    if not mm:
        return None
    diffs = []
    for rows in series.values():
        T = [r[1] for r in rows]
        Z = [r[2] for r in rows]
        diffs += [float(measure.np.interp(t, T, Z)) - z for t, z in zip(*mm) if LATE_T <= t <= max(T)]
    return (min(diffs), max(diffs)) if diffs else None


def validation_section(rel_png, deviations, series, mode, made_by, experiments):
    a, n2 = plan.VALIDATION_A, plan.VALIDATION_N2
    out = ["## Validation: the dam-break front and the residual column against experiment", "",
           f"Made by `{made_by}`; CSVs {csv_ref('validation.csv')} (our series), {csv_ref('validation_deviation.csv')}, "
           "and the experimental points with their sources in `tools/reproduction/dam_break_experiments.csv`.", "",
           f"The scene is `{plan.VALIDATION_SCENE}` with its block cut to a column a = {a} m wide and "
           f"{n2 * a:g} m high (n² = {n2}, `--set fluid_blocks.0.max=[{a},2,{n2 * a:g}]`), the case both "
           "experiments tabulate; it spans the box's 2 m depth, so the flow is the two-dimensional collapse. "
           "Non-dimensional as Martin & Moyce (1952): front Z = z/a against T = n t √(g/a) (= t √(2g/a) "
           "for n² = 2, Koshizuka & Oka's form), column H = h/(n² a) against τ = t √(g/a). z is the "
           "furthest fluid particle from the wall (its centre plus r, skipping the two furthest out, "
           "droplets ahead of the sheet), h the highest particle of the layer at the wall (within 2 r of the "
           "particle nearest it; plus r), from "
           f"particle files every {plan.VALIDATION_VTK_EVERY} steps. The front reaches the far wall (Z = "
           f"{5 / a:.2f}) at T ≈ 4.5; later points are of the reflected flow.", ""]
    out += ["The experimental points:", ""] + [f"- {src}." for src in EXPERIMENT_SOURCES] + [""]
    out += image(rel_png, "validation") if rel_png else ["(no plot: see the notes at the top)", ""]
    body = [[label(m), d, q, fmt(dev, 3), fmt(signed, 3), n] for m, d, q, dev, signed, n in deviations]
    if body:
        out += ["Ours against each experiment at the experiment's times that our run covers (ours interpolated; "
                "a positive mean difference: our front ahead of, or our column above, the experiment's):", ""]
        out += md_table(["method", "experiment", "quantity", "mean abs. difference", "mean difference", "points"],
                        body) + [""]
        out += validation_observations(deviations, experiments, series, mode)
    if not series:
        out += ["No validation run finished.", ""]
    return out


# ---------------------------------------------------------------------------------------------
# The whole document.

def header(info, mode, statuses):
    counts = {}
    for s in statuses:
        counts[s.get("status", "not run")] = counts.get(s.get("status", "not run"), 0) + 1
    out = ["# The paper's results, reproduced from our runs", "",
           f"- Made by: `{info['command']}` ({mode.name} mode); re-running it remakes every table, figure and "
           "CSV here (the runs go to `" + info["out"] + "`).",
           f"- When: {info['date']}; wall time {info['wall_min']:.1f} min for all of it.",
           f"- Engine: commit {info['commit']}, binary `{info['binary']}`, backend `{info['backend']}`.",
           f"- Machine: {info['machine']}; load average {info['load']}.",
           "- Runs: " + ", ".join(f"{n} {status_word(k) or 'finished'}" for k, n in sorted(counts.items())) + ".",
           "- The paper: shared/paper/dfpbf-wind-waves.txt (section 4); its times are of an "
           f"{paper.MACHINE}.", ""]
    if mode.name != "full":
        out += [f"**{mode.name.capitalize()} mode.** Its numbers approximate the full runs'; what it shortens:", ""]
        out += [f"- {n}" for n in mode.notes]
        out += ["", "The full mode (`tools/reproduce.py --backend cuda` on the GPU machine, or on a workstation) runs "
                "every scene as shipped.", ""]
    if info.get("no_plots"):
        out += [f"**No plots**: {info['no_plots']}", ""]
    return out


def failures_section(statuses):
    bad = [s for s in statuses if s.get("status") == runner.FAILED]
    unavailable = sorted({s.get("method") for s in statuses if s.get("status") == runner.UNAVAILABLE})
    out = []
    if unavailable:
        out += ["## Methods not available in this binary", "",
                "Refused by this binary's scene loader as an unknown solver.method: "
                + ", ".join(f"`{m}`" for m in unavailable)
                + ". Their rows and panels say so; re-run the command with a binary that has them.", ""]
    if bad:
        out += ["## Failed runs", ""]
        for s in bad:
            out += [f"### {s['name']}: {s.get('message', '')}", "", f"`{s.get('command', '')}`", "", "```"]
            out += s.get("tail", []) + ["```", ""]
    return out


def runs_section(statuses):
    body = [[s["name"], status_word(s.get("status")) or "ok", fmt(s.get("wall_s")), f"`{s.get('command', '')}`"]
            for s in statuses]
    return ["## Every run", "", "Logs: `runs/<name>.log` in the output folder.", ""] + \
        md_table(["run", "status", "wall s", "command"], body) + [""]


def write(path, sections):
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    partial = path + ".partial"
    with open(partial, "w") as f:
        f.write("\n".join(line for section in sections for line in section).rstrip() + "\n")
    os.replace(partial, path)


def differences_section(mode):
    """What is known to differ from the paper's set-up, whatever the numbers: said once, so that
    each table's observations above can be read against it."""
    out = ["## What differs from the paper's set-up", "",
           "- **Scenes.** The paper writes its sizes with y up; ours have z up (docs/scenes.md). Table 1, Table 2 "
           "and Figure 8 use the paper's blocks and fluid counts to the last digit (34,749 is its 34.8k); its "
           "Figure 9 block at r = 1/37 m holds 59,616 particles (the paper says 57.9k, which no radius gives for "
           "its stated block); the lighthouse and lifebuoy scenes are sized by us, the paper's text gives none.",
           "- **Boundary.** The paper samples the 34.8k box with 106.2k non-uniform boundary particles; ours is "
           "a uniform layer at spacing 1.28 r, 105,846 particles, with calibrated volumes (bodies at spacing r).",
           "- **The stop criterion.** Every method stops when the mean of max(ρ/ρ0 − 1, 0) over the fluid is at "
           "most η (and while one particle is more than 3 % compressed, which no shipped scene reaches). The "
           "paper does not define over which particles its mean runs, nor over which steps its Table 1 "
           "averages; a mean over more (or under-dense) particles would stop earlier.",
           "- **The time step.** Fixed Δt = 0.005 s, which Table 2 and Figures 8–9 state. The paper's default is "
           "adaptive; bench/RESULTS.md measured that the CFL step gives Table 1's counts to 0.1, since it stays "
           "at its 0.005 s bound on these scenes.",
           f"- **Times.** The paper's are of its C++ code on its {paper.MACHINE}; ours are of the "
           "machine named at the top. The speed-up is of hardware and implementation together, not of a method.",
           "- **Figure 5.** metrics.csv has the mean density error, not the mean density the paper plots (see there).",
           "- **Figures 6–7.** Their captions in the paper name PBF, DFPBF and rDFPBF, its Table 2 (whose data they "
           "plot) PBF, RPBF and rDFPBF; we plot Table 2's three.",
           "- **Figure 8.** Our colour map is sqrt((|v| − V0)/(V − V0)) from blue to red, a non-linear map as the "
           "paper's (whose exact map it does not give); the camera is the scene's default.",
           "- **DFSPH.** Not in the paper's Table 1; the paper shows it only in Figure 8. Its reference number is "
           "SPlisHSPlasH's DFSPH on this scene, measured by us (shared/DESIGN.md).", ""]
    if mode.name != "full":
        out += [f"- **{mode.name.capitalize()} mode** (the list at the top): shorter runs and coarser particles; "
                "the means over the first steps of a run differ from those over the whole run (the first steps are "
                "the column's collapse, the rest its sloshing), and coarse particles need fewer iterations "
                "(a Jacobi solve needs about one iteration a layer).", ""]
    return out
