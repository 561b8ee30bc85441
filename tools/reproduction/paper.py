"""What the paper (shared/paper/dfpbf-wind-waves.txt) reports, in one place: its Table 1 and
Table 2, the instants of its figures, and its machine. tools/paper-tables.py and
tools/reproduce.py both read these."""

# Table 1 (section 4.1): mean iterations a step on the 34.8k dam break.
# method: ((density, velocity, total) at eta = 0.01 %, (density, velocity, total) at 0.001 %).
TABLE1 = {
    "pbf": ((9.7, 0.0, 9.7), (15.8, 0.0, 15.8)),
    "dfpbf": ((9.4, 1.3, 10.7), (15.4, 1.3, 16.7)),
    "rdfpbf": ((6.9, 1.5, 8.5), (10.6, 1.5, 12.1)),
}
TABLE1_ETAS = ("1e-4", "1e-5")  # the two stop criteria, as --set solver.density_error values
ETA_NAMES = {"1e-4": "0.01 %", "1e-5": "0.001 %"}

# The DFSPH figure the issue and shared/DESIGN.md measured with SPlisHSPlasH 2.16 on a 2-core
# machine (34,749 particles, 0.01 % density and 0.1 % divergence error): not the paper's.
SPLISHSPLASH_DFSPH = (14.4, 5.8)

# Table 2 (section 4.1): mean density-solver time a step, ms, on the paper's CPU, dt = 0.005 s,
# eta = 0.01 %. scene suffix: (PBF, RPBF, rDFPBF).
TABLE2 = {
    "19k": (213.24, 150.41, 141.39),
    "35k": (594.73, 401.90, 363.10),
    "58k": (1760.28, 1040.89, 899.35),
    "73k": (3074.52, 1716.63, 1444.79),
}
TABLE2_METHODS = ("pbf", "rpbf", "rdfpbf")
TABLE2_COUNTS = {"19k": "19.3k", "35k": "34.8k", "58k": "58.0k", "73k": "73.4k"}
TABLE2_PARTICLES = {"19k": 19300, "35k": 34800, "58k": 58000, "73k": 73400}

# Section 4: "AMD Ryzen 7 3700X 8-Core CPU (3.59 GHz) ... NVIDIA GeForce GTX 2070 SUPER GPU";
# the physics ran on the CPU (C++), the GPU drew.
MACHINE = "AMD Ryzen 7 3700X (8 cores, 3.59 GHz)"

# The instants of the figures, s (sections 4.1 and 4.2). Figure 13's text names none.
FIG8_INSTANTS = (1.00, 2.25, 3.00)
FIG9_INSTANTS = (1.50, 2.40, 4.50, 13.3)
FIG11_INSTANTS = (2.0, 3.5, 6.5, 13.75)
FIG13_INSTANTS = None

# Methods in the order the paper's figures show them.
FIG5_METHODS = ("pbf", "dfpbf", "rdfpbf")
FIG8_METHODS = ("pbf", "dfsph", "dfpbf", "rdfpbf")
