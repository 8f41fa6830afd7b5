#!/usr/bin/env python3
"""Figures of one `fluidbed run --out DIR` folder (`fluidbed plot DIR`).

Reads DIR/timeseries.csv (columns: docs/output.md) and the last DIR/fluid_NNNNN.vtk (legacy VTK,
BINARY, big-endian; the CELL_DATA `voidage`), and writes into DIR/plots/ (or --out):
- history.png: bed height, mean bed voidage, and pressure drop over the buoyant bed weight
  against run time (the inlet velocity on a second axis);
- voidage.png: the last voidage field.
Exit 0, or 2 with a message when DIR is not a run folder.
"""
import argparse
import csv
import glob
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_series(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if len(rows) < 2:
        raise ValueError(f"{path} has no rows")
    head = rows[0]
    data = np.array([[float(x) for x in r] for r in rows[1:] if len(r) == len(head)])
    return {name: data[:, k] for k, name in enumerate(head)}


def read_cell_scalar(path, name):
    """(nx, ny, dx, dy, values[ny, nx]) of a CELL_DATA scalar of a fluidbed fluid VTK file."""
    with open(path, "rb") as f:
        blob = f.read()
    lines, pos, header = [], 0, {}
    while True:  # header lines up to CELL_DATA
        end = blob.index(b"\n", pos)
        line = blob[pos:end].decode()
        pos = end + 1
        words = line.split()
        if words and words[0] in ("DIMENSIONS", "SPACING", "CELL_DATA"):
            header[words[0]] = words[1:]
        if words and words[0] == "CELL_DATA":
            break
    nx, ny = int(header["DIMENSIONS"][0]) - 1, int(header["DIMENSIONS"][1]) - 1
    dx, dy = float(header["SPACING"][0]), float(header["SPACING"][1])
    n = nx * ny
    while pos < len(blob):
        end = blob.index(b"\n", pos)
        words = blob[pos:end].decode(errors="replace").split()
        pos = end + 1
        if not words:
            continue
        if words[0] == "SCALARS":
            pos = blob.index(b"\n", pos) + 1  # LOOKUP_TABLE line
            values = np.frombuffer(blob, dtype=">f8", count=n, offset=pos)
            if words[1] == name:
                return nx, ny, dx, dy, values.reshape(ny, nx)
            pos += 8 * n
        elif words[0] == "VECTORS":
            pos += 8 * 3 * n
    raise ValueError(f"{path}: no cell scalar {name}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir")
    ap.add_argument("--out", help="folder for the PNGs (default DIR/plots)")
    a = ap.parse_args()
    series = os.path.join(a.dir, "timeseries.csv")
    if not os.path.isfile(series):
        print(f"fluidbed plot: {a.dir} is not a run folder (no timeseries.csv)", file=sys.stderr)
        return 2
    out = a.out or os.path.join(a.dir, "plots")
    os.makedirs(out, exist_ok=True)
    try:
        ts = read_series(series)
    except (ValueError, OSError) as e:
        print(f"fluidbed plot: {e}", file=sys.stderr)
        return 2
    t = ts["t"]
    fig, axes = plt.subplots(3, 1, figsize=(7, 8), sharex=True)
    axes[0].plot(t, 1e3 * ts["bed_height"], color="C0", label="bed surface")
    if "top_particles_height" in ts:
        axes[0].plot(t, 1e3 * ts["top_particles_height"], color="C0", alpha=0.35, lw=0.8,
                     label="top particles")
    axes[0].set_ylabel("height [mm]")
    axes[0].legend(loc="best", fontsize=8)
    u = axes[0].twinx()
    u.step(t, 1e3 * ts["U_in"], where="post", color="C3", lw=0.8)
    u.set_ylabel("U_in [mm/s]", color="C3")
    axes[1].plot(t, ts["eps_bed"], color="C1")
    axes[1].set_ylabel("mean bed voidage [-]")
    weight = ts["bed_weight_per_area"]
    ratio = np.where(weight > 0, ts["pressure_drop"] / np.where(weight > 0, weight, 1), np.nan)
    axes[2].plot(t, ratio, color="C2")
    axes[2].axhline(1.0, color="0.5", lw=0.8, ls="--")
    axes[2].set_ylabel("pressure drop / bed weight [-]")
    axes[2].set_xlabel("run time t [s]")
    fig.suptitle(os.path.basename(os.path.normpath(a.dir)))
    fig.tight_layout()
    fig.savefig(os.path.join(out, "history.png"), dpi=110)
    plt.close(fig)
    written = ["history.png"]
    fields = sorted(glob.glob(os.path.join(a.dir, "fluid_*.vtk")))
    if fields:
        nx, ny, dx, dy, eps = read_cell_scalar(fields[-1], "voidage")
        width, height = nx * dx, ny * dy
        fig, ax = plt.subplots(figsize=(3 + 4 * min(1.0, width / height), 6))
        im = ax.imshow(eps, origin="lower", extent=[0, 1e3 * width, 0, 1e3 * height],
                       aspect="auto" if nx == 1 else "equal", cmap="viridis", vmin=0.35, vmax=1.0)
        fig.colorbar(im, ax=ax, label="voidage [-]")
        ax.set_xlabel("x [mm]")
        ax.set_ylabel("y [mm]")
        ax.set_title(f"voidage, {os.path.basename(fields[-1])}")
        fig.tight_layout()
        fig.savefig(os.path.join(out, "voidage.png"), dpi=110)
        plt.close(fig)
        written.append("voidage.png")
    print(f"fluidbed plot: wrote {', '.join(written)} in {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
