#!/usr/bin/env python3
"""Scene round trip and `fluidbed run --resume DIR`, on both shipped scenes (reduced beds).

Reference: the scene and CoupledRun contracts (scene.hpp, coupled_run.hpp), checked byte for
byte, tolerance zero:
- `fluidbed scene --print X > f.toml` then `fluidbed run f.toml` is the run of X;
- a run folder's scene.toml, run again, is the run that wrote it;
- a run stopped at T/2 and extended with `--resume DIR --duration T` is the uninterrupted run
  to T: the same time series, the same last snapshot, the same .pvd series; rows that a killed
  run wrote after its last checkpoint are dropped;
- a run killed with SIGKILL after a checkpoint and resumed to its end is the whole run;
- a resume that changes a physics key, does not extend the run or has no checkpoint is refused.
Usage: check_run_resume.py FLUIDBED WORKDIR
"""
import filecmp
import os
import shutil
import signal
import subprocess
import sys
import time

# Each shipped scene reduced to about 200 particles (a narrow, low box; coarse cells). The
# reductions are the same for every run of a scene, so the runs compare byte for byte.
CASES = {
    "water-glass": (["particles.count=200", "box.width=0.003", "box.height=0.012",
                     "fluid.nx=3", "fluid.ny=24", "run.output_interval=0.004",
                     "run.snapshot_interval=0.01"], 0.04),
    "alumina-air": (["particles.count=200", "box.width=0.0012", "box.height=0.005",
                     "fluid.nx=2", "fluid.ny=20", "run.output_interval=0.001",
                     "run.snapshot_interval=0.002"], 0.008),
}


def fluidbed(exe, *args):
    return subprocess.run([exe, *args], capture_output=True, text=True)


def same(problems, a, b, what):
    if not filecmp.cmp(a, b, shallow=False):
        problems.append(f"{what}: {b} differs from {a}")


def check_scene(exe, work, name, sets, duration, problems):
    setargs = [x for s in sets for x in ("--set", s)]
    base = os.path.join(work, name)
    os.makedirs(base)
    ref = os.path.join(base, "uninterrupted")
    p = fluidbed(exe, "run", name, *setargs, "--duration", str(duration), "--out", ref, "--quiet")
    if p.returncode != 0:
        problems.append(f"{name}: the reference run failed: {p.stderr.strip()}")
        return
    # 1. print, then run the printed file
    p = fluidbed(exe, "scene", "--print", name, *setargs)
    printed = os.path.join(base, "printed.toml")
    with open(printed, "w") as f:
        f.write(p.stdout)
    sections = [l for l in p.stdout.splitlines() if l.startswith("[")]
    if len(sections) != len(set(sections)):
        problems.append(f"{name}: scene --print names a section twice: {sections}")
    def rerun(folder, what, *args):
        out = os.path.join(base, folder)
        p = fluidbed(exe, "run", *args, "--out", out, "--quiet")
        if p.returncode != 0:
            problems.append(f"{name}: {what} does not run: {p.stderr.strip()}")
        else:
            same(problems, os.path.join(ref, "timeseries.csv"), os.path.join(out, "timeseries.csv"),
                 f"{name}: {what}")

    rerun("from-printed", "the printed scene", printed, "--duration", str(duration))
    # 2. the run folder's scene.toml, run again (its run.duration is the time that ran)
    rerun("rerun", "the run folder's scene.toml", os.path.join(ref, "scene.toml"))
    # 3. half, then resume to the end; checkpoints at every fluid step on the way
    part = os.path.join(base, "resumed")
    p = fluidbed(exe, "run", name, *setargs, "--set", "run.checkpoint_interval=1e-9",
                 "--duration", str(duration / 2), "--out", part, "--quiet")
    if p.returncode != 0:
        problems.append(f"{name}: the first half failed: {p.stderr.strip()}")
        return
    with open(os.path.join(part, "timeseries.csv"), "a") as f:
        f.write("99,0,0,0,0,0,0,0,0,0,0,0,0,0,0\n")  # a row written after the last checkpoint
    # run.* keys may change on a resume: the checkpoint interval goes back to its default
    p = fluidbed(exe, "run", "--resume", part, "--duration", str(duration), "--set",
                 "run.checkpoint_interval=600", "--quiet")
    if p.returncode != 0:
        problems.append(f"{name}: --resume failed: {p.stderr.strip()}")
        return
    for f in ("timeseries.csv", "particles.pvd", "fluid.pvd", "scene.toml"):
        same(problems, os.path.join(ref, f), os.path.join(part, f), f"{name}: resume")
    snaps = sorted(x for x in os.listdir(ref) if x.endswith(".vtk"))
    if snaps != sorted(x for x in os.listdir(part) if x.endswith(".vtk")):
        problems.append(f"{name}: the resumed run wrote other snapshots than {snaps}")
    else:
        for x in snaps:
            same(problems, os.path.join(ref, x), os.path.join(part, x), f"{name}: resume")
    # 4. refusals
    for args, expect in (
        (["--duration", str(2 * duration), "--set", "fluid.nx=5"], "only run.* keys"),
        (["--duration", str(duration / 4)], "must exceed the time the run reached"),
    ):
        p = fluidbed(exe, "run", "--resume", part, *args, "--quiet")
        if p.returncode == 0 or expect not in p.stderr:
            problems.append(f"{name}: resume {args} was not refused with '{expect}': "
                            f"rc {p.returncode}, {p.stderr.strip()}")
    shutil.rmtree(os.path.join(part, "checkpoint"))
    p = fluidbed(exe, "run", "--resume", part, "--duration", str(2 * duration), "--quiet")
    if p.returncode == 0 or "no checkpoint there" not in p.stderr:
        problems.append(f"{name}: a folder without a checkpoint was not refused: {p.stderr.strip()}")


def check_kill(exe, work, problems):
    """A run killed (SIGKILL) after a checkpoint and resumed to its end is the whole run."""
    name, (sets, _) = "water-glass", CASES["water-glass"]
    setargs = [x for s in sets for x in ("--set", s)] + ["--set", "run.checkpoint_interval=0.3"]
    duration = "0.4"  # about 3 s of wall time: the kill lands mid-run
    base = os.path.join(work, "kill")
    whole, killed = os.path.join(base, "whole"), os.path.join(base, "killed")
    p = fluidbed(exe, "run", name, *setargs, "--duration", duration, "--out", whole, "--quiet")
    if p.returncode != 0:
        problems.append(f"kill: the whole run failed: {p.stderr.strip()}")
        return
    proc = subprocess.Popen([exe, "run", name, *setargs, "--duration", duration, "--out", killed,
                             "--quiet"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    info = os.path.join(killed, "checkpoint", "checkpoint.json")
    deadline = time.time() + 60
    while not os.path.exists(info) and proc.poll() is None and time.time() < deadline:
        time.sleep(0.05)
    time.sleep(0.4)  # past the first checkpoint: rows are written after it
    if proc.poll() is not None:
        problems.append("kill: the run ended before it could be killed (make it longer)")
        return
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    p = fluidbed(exe, "run", "--resume", killed, "--duration", duration, "--quiet")
    if p.returncode != 0:
        problems.append(f"kill: --resume failed: {p.stderr.strip()}")
        return
    same(problems, os.path.join(whole, "timeseries.csv"), os.path.join(killed, "timeseries.csv"),
         "kill and resume")


def main():
    exe, work = sys.argv[1], sys.argv[2]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    problems = []
    for name, (sets, duration) in CASES.items():
        check_scene(exe, work, name, sets, duration, problems)
    check_kill(exe, work, problems)
    for m in problems:
        print("FAIL:", m)
    print("round trip and resume:", "ok" if not problems else f"{len(problems)} problem(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
