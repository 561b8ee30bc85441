"""Which runs each mode makes: the paper's scenes, methods and instants, and how quick mode and
the smallest case shorten them.

A Case is one `dfpbf run`. A FrameFigure is a grid of frames (rows: methods or scenes, columns:
instants) made from frame runs. The full mode runs the shipped scenes as they are; the quick mode
keeps the paper's resolution where a table depends on it (Tables 1 and 2, Figure 5: the first
steps only) and coarsens the particle radius where only a picture or a front position is wanted
(Figures 8, 9, 11, 13 and the validation), so that all of it fits 20 minutes of a 2-core CPU.
"""
from dataclasses import dataclass, field

from . import paper

FPS = 20  # frames a simulated second: k/20 hits every instant of the paper (1.00 ... 13.75 s)
DT = 0.005  # the shipped scenes' fixed step, s
# The validation column: dam_break_67k's box with a column a wide and 2a high (n^2 = 2, as in
# Martin & Moyce's tabulated case and Koshizuka & Oka's experiment), spanning the box's depth.
VALIDATION_A = 0.75
VALIDATION_N2 = 2
VALIDATION_SCENE = "dam_break_67k"
VALIDATION_VTK_EVERY = 4  # steps between particle files: 0.02 s, 50 points a second


@dataclass(frozen=True)
class Case:
    name: str  # the run's folder under OUT/runs
    part: str  # table1, table2, fig8, validation, fig9, fig11, fig13
    scene: str  # a file stem in scenes/
    method: str = ""  # "" keeps the scene's own
    steps: int = 0  # 0: the duration below, or the scene's own
    duration: float = 0.0
    radius: float = 0.0  # 0: the scene's own particle radius
    sets: tuple = ()  # more --set KEY=VALUE
    frames: bool = False
    vtk_every: int = 0


@dataclass(frozen=True)
class FrameFigure:
    part: str
    title: str
    instants: tuple
    rows: tuple  # (label, Case) per row
    note: str = ""
    paper_instants: tuple = ()  # the figure's instants before the mode dropped any


@dataclass(frozen=True)
class Mode:
    name: str
    table1_methods: tuple
    table1_steps: int  # 0: the whole run
    table2_scenes: tuple
    table2_steps: int
    fig8_methods: tuple
    fig8_radius: float
    fig8_instants: tuple
    validation_methods: tuple
    validation_radius: float
    validation_duration: float
    wind_scenes: tuple
    lighthouse_scenes: tuple
    lifebuoy_scenes: tuple
    body_radius: float  # 0: the scenes' own
    wind_radius: float
    last_instant: float  # frames after this are not made (quick mode)
    frame_size: tuple
    notes: tuple = field(default_factory=tuple)


ALL_METHODS = ("pbf", "dfpbf", "rdfpbf", "dfsph")
WIND_SCENES = ("wind_block_none", "wind_block_x10", "wind_block_x15_z8", "wind_block_x18_z05")
LIGHTHOUSE_SCENES = ("lighthouse_no_wind", "lighthouse_wind_t6_pw075", "lighthouse_wind_t5_pw1")
LIFEBUOY_SCENES = ("lifebuoy_no_wind", "lifebuoy_wind_x18_z05", "lifebuoy_wind_x15_z8")
# Figure 13's text names no instants: ours, the lifebuoy's drop (it lands at about 0.3 s), its
# first rides and the end of the scene.
LIFEBUOY_INSTANTS = (0.5, 2.0, 5.0, 10.0)

FULL = Mode(
    name="full", table1_methods=ALL_METHODS, table1_steps=0,
    table2_scenes=("19k", "35k", "58k", "73k"), table2_steps=0,
    fig8_methods=paper.FIG8_METHODS, fig8_radius=0.0, fig8_instants=paper.FIG8_INSTANTS,
    validation_methods=ALL_METHODS, validation_radius=0.0, validation_duration=1.5,
    wind_scenes=WIND_SCENES, lighthouse_scenes=LIGHTHOUSE_SCENES, lifebuoy_scenes=LIFEBUOY_SCENES,
    body_radius=0.0, wind_radius=0.0, last_instant=1e9, frame_size=(960, 540),
    notes=("every scene as shipped, at its own particle radius, for its whole duration "
           "(the figures' runs end at their last instant)",))

QUICK = Mode(
    name="quick", table1_methods=ALL_METHODS, table1_steps=60,
    table2_scenes=("19k", "35k", "58k", "73k"), table2_steps=20,
    fig8_methods=paper.FIG8_METHODS, fig8_radius=0.05, fig8_instants=paper.FIG8_INSTANTS,
    validation_methods=ALL_METHODS, validation_radius=0.03, validation_duration=1.0,
    wind_scenes=("wind_block_x18_z05",),
    lighthouse_scenes=("lighthouse_no_wind", "lighthouse_wind_t5_pw1"),
    lifebuoy_scenes=("lifebuoy_no_wind", "lifebuoy_wind_x15_z8"),
    body_radius=0.038, wind_radius=0.054, last_instant=6.5, frame_size=(640, 360),
    notes=("Table 1 and Figure 5: the first 60 steps (0.3 s) of the 3 s dam break, at the paper's "
           "resolution: the means are of the first collapse only, not of the whole run",
           "Table 2 and Figures 6-7: the first 20 steps of each dam break; the times are of a 2-core "
           "CPU that may be shared",
           "Figure 8: r = 0.05 m (3,724 particles, not 67,081); the flow's shape, not its detail",
           "validation: r = 0.03 m (9,216 particles in the n² = 2 column, 12 across its width), 1.0 s",
           "Figures 9, 11, 13: one wind block (x18_z05), the lighthouse and the lifebuoy without wind "
           "and with one wind, coarser particles (r = 0.054 m wind block, 0.038 m body scenes), and only "
           "the instants up to 6.5 s"))

SMALLEST = Mode(
    name="smallest", table1_methods=ALL_METHODS, table1_steps=8,
    table2_scenes=("19k",), table2_steps=8,
    fig8_methods=("pbf", "rdfpbf"), fig8_radius=0.06, fig8_instants=(0.25, 0.5),
    validation_methods=("rdfpbf",), validation_radius=0.05, validation_duration=0.3,
    wind_scenes=(), lighthouse_scenes=(), lifebuoy_scenes=("lifebuoy_no_wind",),
    body_radius=0.045, wind_radius=0.054, last_instant=0.5, frame_size=(320, 180),
    notes=("the smallest case, for CI: every part but Figures 9 and 11 in miniature (a few steps, "
           "coarse particles, instants of 0.25 s and 0.5 s); its numbers check the tool, not the paper",))

MODES = {m.name: m for m in (FULL, QUICK, SMALLEST)}


def table1_cases(mode):
    return [Case(f"table1-{m}-{eta}", "table1", "dam_break_35k", m, steps=mode.table1_steps,
                 sets=(f"solver.density_error={eta}",))
            for eta in paper.TABLE1_ETAS for m in mode.table1_methods]


def table2_cases(mode):
    return [Case(f"table2-{m}-{s}", "table2", f"dam_break_{s}", m, steps=mode.table2_steps)
            for s in mode.table2_scenes for m in paper.TABLE2_METHODS]


def run_length(instants, mode):
    """The simulated time a frame run needs: up to its last instant kept, and one step more, so that
    the frame of that instant is written whatever the rounding of the step times."""
    kept = [t for t in instants if t <= mode.last_instant + 1e-9]
    return kept, max(kept) + 2 * DT


def fig8_figure(mode):
    kept, duration = run_length(mode.fig8_instants, mode)
    rows = tuple((m, Case(f"fig8-{m}", "fig8", "dam_break_67k", m, duration=duration,
                          radius=mode.fig8_radius, frames=True)) for m in mode.fig8_methods)
    return FrameFigure("fig8", "Figure 8: the 67.1k dam break", tuple(kept), rows,
                       paper_instants=mode.fig8_instants)


def scene_figure(part, title, scenes, instants, radius, mode, note=""):
    kept, duration = run_length(instants, mode)
    rows = tuple((s, Case(f"{part}-{s}", part, s, duration=duration, radius=radius, frames=True))
                 for s in scenes)
    return FrameFigure(part, title, tuple(kept), rows, note, paper_instants=tuple(instants))


def frame_figures(mode):
    figures = [fig8_figure(mode)]
    families = (
        ("fig9", "Figure 9: the wind blocks", mode.wind_scenes, paper.FIG9_INSTANTS, mode.wind_radius, ""),
        ("fig11", "Figure 11: the lighthouse", mode.lighthouse_scenes, paper.FIG11_INSTANTS,
         mode.body_radius, ""),
        ("fig13", "Figure 13: the lifebuoy", mode.lifebuoy_scenes, LIFEBUOY_INSTANTS, mode.body_radius,
         "the paper's text names no instants for Figure 13; these are ours"),
    )
    for part, title, scenes, instants, radius, note in families:
        if scenes:
            inst = instants if mode.name != "smallest" else mode.fig8_instants
            figures.append(scene_figure(part, title, scenes, inst, radius, mode, note))
    return figures


def validation_cases(mode):
    a, h = VALIDATION_A, VALIDATION_N2 * VALIDATION_A
    block = f"fluid_blocks.0.max=[{a},2,{h}]"
    return [Case(f"validation-{m}", "validation", VALIDATION_SCENE, m, duration=mode.validation_duration,
                 radius=mode.validation_radius, sets=(block,), vtk_every=VALIDATION_VTK_EVERY)
            for m in mode.validation_methods]


def all_cases(mode, parts):
    """Every run of the mode, in the order they are made, limited to the parts asked for."""
    cases = []
    if "table1" in parts:
        cases += table1_cases(mode)
    if "table2" in parts:
        cases += table2_cases(mode)
    if "validation" in parts:
        cases += validation_cases(mode)
    for fig in frame_figures(mode):
        if fig.part in parts:
            cases += [case for _, case in fig.rows]
    return cases


PARTS = ("table1", "table2", "validation", "fig8", "fig9", "fig11", "fig13")
