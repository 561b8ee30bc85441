"""Running the engine: one `dfpbf run` a Case, its log and a status file beside its folder, and
what the binary and the machine are (methods, card, commit), so that the report can say it.

A run that fails does not stop the tool: its status says failed, with the last lines of its log.
A method the binary does not know (DFSPH before it lands) is "unavailable", found from the scene
loader's error for solver.method, which comes before anything is computed. (`dfpbf info`'s
method list is not asked: it is a fixed line that lagged behind the registry once.)
"""
import json
import os
import platform
import shutil
import subprocess
import time

LOG_TAIL_LINES = 8
OK, FAILED, UNAVAILABLE = "ok", "failed", "unavailable"


class Context:
    """What every run shares: the binary, the backend, the repository and the output folder."""

    def __init__(self, binary, backend, repo, out, fps, frame_size):
        self.binary = os.path.abspath(binary)
        self.backend = backend
        self.repo = repo
        self.out = out
        self.fps = fps
        self.frame_size = frame_size
        self.runs = os.path.join(out, "runs")


def command(case, ctx, folder):
    """The dfpbf command line of a case, relative to the repository root (scenes/...)."""
    cmd = [ctx.binary, "run", f"scenes/{case.scene}.json", "--backend", ctx.backend, "--out", folder, "--quiet"]
    if case.method:
        cmd += ["--method", case.method]
    if case.steps:
        cmd += ["--steps", str(case.steps)]
    elif case.duration:
        cmd += ["--duration", f"{case.duration:g}"]
    if case.radius:
        cmd += ["--set", f"particle_radius={case.radius:g}"]
    for s in case.sets:
        cmd += ["--set", s]
    if case.vtk_every:
        cmd += ["--vtk-every", str(case.vtk_every)]
    if case.frames:
        cmd += ["--fps", str(ctx.fps), "--width", str(ctx.frame_size[0]), "--height", str(ctx.frame_size[1])]
    else:
        cmd += ["--no-frames"]
    return cmd


def status_path(ctx, case):
    return os.path.join(ctx.runs, case.name + ".json")


def read_status(ctx, case):
    try:
        with open(status_path(ctx, case)) as f:
            return json.load(f)
    except (OSError, ValueError):
        return {"name": case.name, "status": "not run", "message": "no status file (not run yet)"}


def unknown_method(log_text, method):
    """The loader refuses a method it does not know with "key 'solver.method': expected one of"."""
    return bool(method) and "'solver.method'" in log_text and f'"{method}"' in log_text


def log_tail(text):
    return [line for line in text.splitlines() if line.strip()][-LOG_TAIL_LINES:]


def run_case(case, ctx):
    """Runs one case into OUT/runs/<name>/ (made afresh: an old metrics.csv must not pass for a
    new one) and writes OUT/runs/<name>.json; returns that status."""
    folder = os.path.join(ctx.runs, case.name)
    cmd = command(case, ctx, folder)
    status = {"name": case.name, "part": case.part, "scene": case.scene, "method": case.method,
              "command": " ".join(display(cmd, ctx)), "folder": folder}
    shutil.rmtree(folder, ignore_errors=True)
    os.makedirs(ctx.runs, exist_ok=True)
    started = time.monotonic()
    proc = subprocess.run(cmd, cwd=ctx.repo, capture_output=True, text=True)
    text = proc.stdout + proc.stderr
    with open(os.path.join(ctx.runs, case.name + ".log"), "w") as f:
        f.write(text)
    status.update(returncode=proc.returncode, wall_s=round(time.monotonic() - started, 2), tail=log_tail(text))
    if proc.returncode == 0 and os.path.exists(os.path.join(folder, "metrics.csv")):
        status.update(status=OK, message="")
    elif unknown_method(text, case.method):
        status.update(status=UNAVAILABLE, message=f"method '{case.method}' is not available in this binary")
    else:
        status.update(status=FAILED, message=f"dfpbf exited {proc.returncode}")
    return save(status, ctx, case)


def display(cmd, ctx):
    """The command as the report prints it: paths relative to the repository where they can be."""
    out = []
    for part in cmd:
        if os.path.isabs(part) and part.startswith(ctx.repo + os.sep):
            part = os.path.relpath(part, ctx.repo)
        out.append(f"'{part}'" if any(c in part for c in " []{}") else part)
    return out


def save(status, ctx, case):
    os.makedirs(ctx.runs, exist_ok=True)
    with open(status_path(ctx, case), "w") as f:
        json.dump(status, f, indent=1)
    return status


# ---------------------------------------------------------------------------------------------
# What the report says about where the numbers came from.

def git_commit(repo):
    """The short commit, and where the tree differs from it (the top folders of the changed
    files: "tools, docs" says the engine itself is the commit's)."""
    def git(*args):
        return subprocess.run(["git", *args], cwd=repo, capture_output=True, text=True).stdout
    try:
        commit = git("rev-parse", "--short", "HEAD").strip()
        changed = [line[3:] for line in git("status", "--porcelain").splitlines() if len(line) > 3]
    except OSError:
        return "unknown (no git)"
    tops = sorted({path.strip('"').split("/")[0] for path in changed})
    return (commit or "unknown") + (f" + uncommitted changes in {', '.join(tops)}" if tops else "")


def card_name():
    """The GPU's name from nvidia-smi, as the issue asks for a cuda run's figures."""
    try:
        out = subprocess.run(["nvidia-smi", "--query-gpu=name", "--format=csv,noheader"],
                             capture_output=True, text=True, timeout=30).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return "unknown (no nvidia-smi)"
    return ", ".join(sorted(set(out.splitlines()))) or "unknown (nvidia-smi said nothing)"


def cpu_name():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown CPU"


def machine(backend):
    threads = os.environ.get("OMP_NUM_THREADS") or str(os.cpu_count())
    cpu = f"{cpu_name()}, {os.cpu_count()} cores ({threads} OpenMP threads)"
    return f"{card_name()} (CUDA backend); host {cpu}" if backend == "cuda" else f"{cpu} (CPU backend)"
