"""The PNG plots of the report (matplotlib, Agg: no display needed). Each function takes the
numbers already measured and writes one file; the caller says what the data are.

matplotlib is imported on first use, so that the runs and the CSVs can still be made on a
machine without it (the GPU machine) and the plots made later with --report-only.
"""
import os

COLOURS = {"pbf": "tab:blue", "rpbf": "tab:purple", "dfpbf": "tab:orange", "rdfpbf": "tab:green",
           "dfsph": "tab:red"}
LABELS = {"pbf": "PBF", "rpbf": "RPBF", "dfpbf": "DFPBF", "rdfpbf": "rDFPBF", "dfsph": "DFSPH"}
_plt = None


def pyplot():
    global _plt
    if _plt is None:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        _plt = plt
    return _plt


def available():
    try:
        pyplot()
        return True
    except ImportError:
        return False


def save(fig, path):
    """Writes through a temporary name, so that a failed plot leaves no half file."""
    os.makedirs(os.path.dirname(path), exist_ok=True)
    partial = path + ".partial.png"
    fig.savefig(partial, dpi=110)
    pyplot().close(fig)
    os.replace(partial, path)
    return path


def fig5(series, path, title):
    """series: {method: (time s, density_max ratio, density_error_mean)}; two panels as the
    paper's Figure 5: (a) the mean, (b) the largest density of each step."""
    plt = pyplot()
    fig, (ax_mean, ax_max) = plt.subplots(2, 1, figsize=(8, 7), sharex=True)
    for m, (t, rho_max, err_mean) in series.items():
        ax_mean.plot(t, 100 * err_mean, color=COLOURS.get(m), label=LABELS.get(m, m), lw=1)
        ax_max.plot(t, rho_max, color=COLOURS.get(m), label=LABELS.get(m, m), lw=1)
    ax_mean.set_ylabel("mean density error (%)\n" r"mean of max($\rho/\rho_0 - 1$, 0)")
    ax_max.set_ylabel(r"largest density $\rho_{max}/\rho_0$")
    ax_max.axhline(1.0, color="black", ls=":", lw=1)
    ax_max.set_xlabel("simulated time (s)")
    ax_mean.set_title(title)
    ax_mean.legend()
    for ax in (ax_mean, ax_max):
        ax.grid(alpha=0.3)
    fig.tight_layout()
    return save(fig, path)


def fig6(series, path, title):
    """series: {scene label: {method: (time s, ms_density)}}; one panel a particle count, the
    density solver's time of every step, as the paper's Figure 6."""
    plt = pyplot()
    n = max(1, len(series))
    fig, axes = plt.subplots(n, 1, figsize=(8, 2.4 * n + 0.6), squeeze=False)
    for ax, (label, per_method) in zip(axes[:, 0], series.items()):
        for m, (t, ms) in per_method.items():
            ax.plot(t, ms, color=COLOURS.get(m), label=LABELS.get(m, m), lw=1)
        ax.set_ylabel("ms a step")
        ax.set_title(label, fontsize=10)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    axes[-1, 0].set_xlabel("simulated time (s)")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return save(fig, path)


def fig7(ours, theirs, path, title):
    """ours, theirs: {method: [(particles, ms)]}; the mean density-solver time against the
    particle count, ours solid, the paper's dashed, log scale (they differ by orders)."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(8, 5))
    for m, pts in ours.items():
        if pts:
            ax.plot(*zip(*pts), "o-", color=COLOURS.get(m), label=f"{LABELS.get(m, m)} (ours)")
    for m, pts in theirs.items():
        ax.plot(*zip(*pts), "s--", color=COLOURS.get(m), alpha=0.6, label=f"{LABELS.get(m, m)} (paper)")
    ax.set_yscale("log")
    ax.ticklabel_format(axis="x", useOffset=False, style="plain")
    ax.set_xlabel("fluid particles")
    ax.set_ylabel("mean density-solver time a step (ms)")
    ax.set_title(title, fontsize=10)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    fig.tight_layout()
    return save(fig, path)


def validation(ours, experiments, path, title):
    """ours: {method: rows (t, T, Z, tau, H)}; experiments: {(dataset, quantity): (x, y)}.
    Left: the front Z against T; right: the column H against tau."""
    plt = pyplot()
    fig, (ax_z, ax_h) = plt.subplots(1, 2, figsize=(12, 5))
    markers = {"MM1952": "o", "KO1996": "^"}
    names = {"MM1952": "Martin & Moyce 1952", "KO1996": "Koshizuka & Oka 1996"}
    for (dataset, quantity), (x, y) in sorted(experiments.items()):
        ax = ax_z if quantity == "front" else ax_h
        ax.plot(x, y, markers.get(dataset, "x"), mfc="none", color="black", label=f"{names.get(dataset, dataset)} (exp.)")
    for m, rows in ours.items():
        if rows:
            _, T, Z, tau, H = zip(*rows)
            ax_z.plot(T, Z, color=COLOURS.get(m), label=LABELS.get(m, m))
            ax_h.plot(tau, H, color=COLOURS.get(m), label=LABELS.get(m, m))
    ax_z.set_xlabel(r"$T = n\,t\,\sqrt{g/a}$")
    ax_z.set_ylabel(r"front $Z = z/a$")
    ax_h.set_xlabel(r"$\tau = t\,\sqrt{g/a}$")
    ax_h.set_ylabel(r"column height $H = h/(n^2 a)$")
    ax_z.set_title("surge front", fontsize=10)
    ax_h.set_title("residual column at the wall", fontsize=10)
    for ax in (ax_z, ax_h):
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return save(fig, path)


def frame_grid(rows, instants, path, title):
    """rows: [(label, [png path or None per instant])]; one image, a row a method or scene, a
    column an instant. A missing frame is a grey panel that says so."""
    plt = pyplot()
    n_rows, n_cols = max(1, len(rows)), max(1, len(instants))
    fig, axes = plt.subplots(n_rows, n_cols, figsize=(3.6 * n_cols, 2.2 * n_rows + 0.5), squeeze=False)
    for i, (label, images) in enumerate(rows):
        for j, t in enumerate(instants):
            ax = axes[i, j]
            ax.set_xticks([])
            ax.set_yticks([])
            png = images[j] if j < len(images) else None
            if png:
                ax.imshow(plt.imread(png))
            else:
                ax.set_facecolor("0.85")
                ax.text(0.5, 0.5, "no frame", ha="center", va="center", transform=ax.transAxes)
            if i == 0:
                ax.set_title(f"t = {t:.2f} s", fontsize=9)
            if j == 0:
                ax.set_ylabel(LABELS.get(label, label), fontsize=9)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return save(fig, path)
