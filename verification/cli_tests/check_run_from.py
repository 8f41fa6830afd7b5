#!/usr/bin/env python3
"""`fluidbed run SCENE --from DIR` and `--pack-cache DIR`: a run from an earlier packed bed.

Reference: the CoupledRun contract (coupled_run.hpp): the run from the packed bed is bitwise
the run that packed it (same time series and final particles, byte for byte); a packing key
that differs is refused before any step, naming the key and both values; a folder without a
packed bed is refused. Usage: check_run_from.py FLUIDBED WORKDIR
"""
import filecmp
import os
import shutil
import subprocess
import sys

SCENE = """[particles]
count = 120
E = 1e7
[box]
width = 2e-3
height = 0.01
periodic_x = true
[dem]
dt = 5e-6
E_wall = 1e7
[packing]
lattice_fill = 0.5
random_speed = 0.01
[fluid]
nx = 1
ny = 20
[inlet]
times = [0.0]
velocities = [1.5e-3]
[run]
duration = 0.05
output_interval = 0.005
"""


def run(exe, *args):
    return subprocess.run([exe, "run", *args, "--quiet"], capture_output=True, text=True)


def main():
    exe, work = sys.argv[1], sys.argv[2]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    scene = os.path.join(work, "small.toml")
    with open(scene, "w") as f:
        f.write(SCENE)
    problems = []
    a, b = (os.path.join(work, n) for n in ("packed", "from"))
    p = run(exe, scene, "--out", a)
    if p.returncode != 0:
        return print(f"first run failed: {p.stderr}") or 1
    for name in ("packed.ckpt", "packed.json"):
        if not os.path.isfile(os.path.join(a, name)):
            problems.append(f"the first run wrote no {name}")
    p = run(exe, scene, "--out", b, "--from", a)
    if p.returncode != 0:
        problems.append(f"--from run failed: {p.stderr}")
    for name in ("timeseries.csv", "particles_00001.vtk"):
        if not filecmp.cmp(os.path.join(a, name), os.path.join(b, name), shallow=False):
            problems.append(f"{b}/{name} differs from the run that packed")
    p = run(exe, scene, "--out", os.path.join(work, "bad"), "--from", a, "--set",
            "particles.count=121")
    if p.returncode == 0 or "particles.count = 121" not in p.stderr or "= 120" not in p.stderr:
        problems.append(f"a changed packing key was not refused by name: rc {p.returncode}, "
                        f"{p.stderr.strip()}")
    if os.path.exists(os.path.join(work, "bad", "timeseries.csv")):
        problems.append("the refused run wrote a time series")
    p = run(exe, scene, "--out", os.path.join(work, "none"), "--from", os.path.join(work, "nowhere"))
    if p.returncode == 0 or "no packed bed there" not in p.stderr:
        problems.append(f"a folder without a packed bed was not refused: {p.stderr.strip()}")
    # --pack-cache: the first run packs and stores the bed under its key, the second loads it;
    # both are bitwise the run that packed; another packing key is another entry
    cache = os.path.join(work, "cache")
    c1, c2 = (os.path.join(work, n) for n in ("cached1", "cached2"))
    for out in (c1, c2):
        p = run(exe, scene, "--out", out, "--pack-cache", cache)
        if p.returncode != 0:
            problems.append(f"--pack-cache run failed: {p.stderr}")
    entries = sorted(os.listdir(cache)) if os.path.isdir(cache) else []
    if len(entries) != 1 or not os.path.isfile(os.path.join(cache, entries[0], "packed.ckpt")):
        problems.append(f"the cache holds {entries}, not one packed bed")
    for out in (c1, c2):
        if not filecmp.cmp(os.path.join(a, "timeseries.csv"), os.path.join(out, "timeseries.csv"),
                           shallow=False):
            problems.append(f"{out}/timeseries.csv differs from the run that packed")
    loaded = subprocess.run([exe, "run", scene, "--out", os.path.join(work, "cached3"),
                             "--pack-cache", cache], capture_output=True, text=True)
    if "[pack] loaded from " + os.path.join(cache, entries[0] if entries else "") not in loaded.stdout:
        problems.append("a cache hit does not say where the bed was loaded from")
    p = run(exe, scene, "--out", os.path.join(work, "cached4"), "--pack-cache", cache, "--set",
            "packing.random_speed=0.02")
    if p.returncode != 0 or len(os.listdir(cache)) != 2:
        problems.append(f"another packing key did not get its own entry: {os.listdir(cache)}")
    p = run(exe, scene, "--out", os.path.join(work, "both"), "--pack-cache", cache, "--from", a)
    if p.returncode == 0 or "exclude each other" not in p.stderr:
        problems.append(f"--from with --pack-cache was not refused: {p.stderr.strip()}")
    for m in problems:
        print("FAIL:", m)
    print("run --from:", "ok" if not problems else f"{len(problems)} problem(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
