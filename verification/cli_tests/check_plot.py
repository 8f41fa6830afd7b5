#!/usr/bin/env python3
"""`fluidbed plot DIR` on a run folder, and the binary VTK it reads.

Reference: reports/run_plots.py and docs/output.md. Checks, each exact: the plot writes
plots/history.png and plots/voidage.png (PNG signature); the last fluid VTK holds nx x ny cell
voidages (the scene's 4 x 16), each within [fluid.eps_floor, fluid.eps_ceiling] = [0.25, 1];
the particle VTK holds one point per particle (120) and the id field 0..119; a folder that is
not a run folder is refused with exit status 2.
Usage: check_plot.py FLUIDBED WORKDIR
"""
import os
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "reports"))
import numpy as np  # noqa: E402
import run_plots  # noqa: E402

SETS = ["particles.count=120", "box.width=0.0024", "box.height=0.008", "fluid.nx=4",
        "fluid.ny=16", "run.output_interval=0.005", "inlet.velocities=[0.003]"]


def main():
    exe, work = sys.argv[1], sys.argv[2]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    run = os.path.join(work, "run")
    args = [exe, "run", "water-glass", "--duration", "0.02", "--out", run, "--quiet"]
    for s in SETS:
        args += ["--set", s]
    p = subprocess.run(args, capture_output=True, text=True)
    if p.returncode != 0:
        print("FAIL: the run failed:", p.stderr)
        return 1
    problems = []
    p = subprocess.run([exe, "plot", run], capture_output=True, text=True)
    if p.returncode != 0:
        problems.append(f"fluidbed plot failed: {p.stderr.strip()}")
    for name in ("history.png", "voidage.png"):
        path = os.path.join(run, "plots", name)
        if not os.path.isfile(path):
            problems.append(f"no {path}")
            continue
        with open(path, "rb") as f:
            if f.read(8) != b"\x89PNG\r\n\x1a\n":
                problems.append(f"{path} is not a PNG")
    nx, ny, _, _, eps = run_plots.read_cell_scalar(os.path.join(run, "fluid_00001.vtk"), "voidage")
    if (nx, ny) != (4, 16) or eps.shape != (16, 4):
        problems.append(f"fluid VTK: {nx} x {ny} cells, expected 4 x 16")
    elif not (eps.min() >= 0.25 and eps.max() <= 1.0):
        problems.append(f"fluid VTK voidage outside [0.25, 1]: {eps.min()} .. {eps.max()}")
    with open(os.path.join(run, "particles_00001.vtk"), "rb") as f:
        blob = f.read()
    head = blob[:400].decode(errors="replace")
    if "POINTS 120 double" not in head:
        problems.append("particle VTK: not 120 points")
    at = blob.index(b"SCALARS id int 1\nLOOKUP_TABLE default\n") + len(b"SCALARS id int 1\nLOOKUP_TABLE default\n")
    ids = np.frombuffer(blob, dtype=">i4", count=120, offset=at)
    if not np.array_equal(ids, np.arange(120)):
        problems.append("particle VTK: the id field is not 0..119")
    for field in (b"VECTORS angular_velocity double", b"VECTORS force double",
                  b"VECTORS fluid_force double", b"VECTORS velocity double"):
        if field not in blob:
            problems.append(f"particle VTK lacks {field.decode()}")
    p = subprocess.run([exe, "plot", work], capture_output=True, text=True)
    if p.returncode != 2 or "no timeseries.csv" not in p.stderr:
        problems.append(f"plot of a non-run folder: rc {p.returncode}, {p.stderr.strip()}")
    for m in problems:
        print("FAIL:", m)
    print("fluidbed plot:", "ok" if not problems else f"{len(problems)} problem(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
