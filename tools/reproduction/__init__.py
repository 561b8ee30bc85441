"""The parts of tools/reproduce.py: the paper's numbers, the runs, the measurements, the plots
and the report. Kept as a package so that each part stays short and can be read on its own."""
