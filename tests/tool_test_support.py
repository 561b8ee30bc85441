"""What the tests of the Python tools share (plot_bodies_test.py, plot_scaling_test.py): files
written, a tool run, a PNG's size read, and a Python with matplotlib found."""
import os
import shutil
import struct
import subprocess
import sys
import tempfile

SKIP = 77  # ctest's skip (SKIP_RETURN_CODE)


def write(path, lines):
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def run(python, tool, args, env=None):
    p = subprocess.run([python, tool] + args, capture_output=True, text=True, env=env, timeout=300)
    return p.returncode, p.stdout, p.stderr


def png_size(path):
    """(width, height) of a PNG, or None where the file is not one."""
    with open(path, "rb") as f:
        head = f.read(33)
    if len(head) < 33 or head[:8] != b"\x89PNG\r\n\x1a\n" or head[12:16] != b"IHDR":
        return None
    return struct.unpack(">II", head[16:24])


def python_with_matplotlib():
    """This Python, the python3 on the PATH or /usr/bin/python3 (Debian's python3-matplotlib
    serves the last, which need not be the first on the PATH), whichever has matplotlib first."""
    candidates = [sys.executable, shutil.which("python3"), "/usr/bin/python3"]
    seen = set()
    for p in candidates:
        if not p or not os.path.exists(p) or os.path.realpath(p) in seen:
            continue
        seen.add(os.path.realpath(p))
        if subprocess.run([p, "-c", "import matplotlib"], capture_output=True).returncode == 0:
            return p
    return None


def hidden_matplotlib_env(d):
    """An environment whose PYTHONPATH puts a matplotlib that fails to import first."""
    fake = os.path.join(d, "fake")
    os.makedirs(os.path.join(fake, "matplotlib"), exist_ok=True)
    write(os.path.join(fake, "matplotlib", "__init__.py"), ["raise ImportError('hidden for the test')"])
    return dict(os.environ, PYTHONPATH=fake)


def run_tool_test(name, failures, refusals, plots, without_matplotlib):
    """A tool test's main: TOOL from argv (default ../tools/NAME.py); the refusals with this
    Python, the plots and the missing-matplotlib case with one that has matplotlib. Exit status 1
    where a check failed (`failures` lists them), 77 where no Python here has matplotlib."""
    here = os.path.dirname(os.path.abspath(__file__))
    tool = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "..", "tools", name + ".py")
    with tempfile.TemporaryDirectory(prefix=name.replace("-", "_") + "_test.") as d:
        refusals(sys.executable, tool, d)
        python = python_with_matplotlib()
        if python is not None:
            print("with matplotlib through %s" % python)
            plots(python, tool, d)
            without_matplotlib(python, tool, d)
    if failures:
        print("%d check(s) failed" % len(failures))
        return 1
    if python is None:
        print("SKIP: no Python here has matplotlib (Debian: apt-get install python3-matplotlib); "
              "the refusals passed, the plots were not tried")
        return SKIP
    return 0
