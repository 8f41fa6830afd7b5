#!/usr/bin/env python3
"""Statistics of the paper cases' voidage fields behind the gold README's findings.

The fields (cases/<case>/fields.csv, 3-11 MB a case) are not kept in the repository; this script
reads them from a campaign folder and writes the small summary kept here, field_analysis.json.
Usage: field_analysis.py OUT.json CASE_DIR [CASE_DIR ...]   (/usr/bin/python3: needs NumPy)

Per case, over every snapshot of its fields.csv (written over its steady window):
- the bubble detector as classify_regime (verification/scoring/src/scoring.cpp) applies it: void
  regions, rising tracks with the match bound min(4, 1 + 0.15 m/s x interval / dy) cells, and the
  chance level (the same voids in reversed time); rising tracks with the old fixed 4-cell bound
  in order and with the snapshots in 3 random orders (seeds 1-3);
- the void detections with the cells shuffled within each snapshot (seed 1): spatial coherence;
- rising tracks of the two halves of the window, each tracked on its own;
- each rising track's speed, and the cell-voidage std at 70-90 % of the bed height over that at
  10-30 %;
- the time-mean voidage per column (across the width) and per row band of the bed.
"""
import json
import math
import os
import sys

import numpy as np


def load(path):
    snaps = []
    with open(path) as f:
        for line in f:
            p = line.split(",")
            nx, ny = int(p[1]), int(p[2])
            snaps.append((float(p[0]), nx, ny, float(p[3]), float(p[4]),
                          np.array(p[5:], dtype=float).reshape(ny, nx)))
    return snaps


def bed_rows(g):
    phi = 1 - g.mean(axis=1)
    occupied = np.nonzero(phi > 0.05)[0]
    return int(math.floor(0.9 * (occupied.max() + 1))) if len(occupied) else 0


def voids(g):
    """4-connected regions of >= 2 cells above the detector's threshold (find_bubbles)."""
    ny, nx = g.shape
    nb = bed_rows(g)
    if nb == 0:
        return []
    cells = g[:nb].ravel()
    mean = cells.mean()
    med = np.partition(cells, len(cells) // 2)[len(cells) // 2]
    dev = np.abs(cells - med)
    sigma = 1.4826 * np.partition(dev, len(dev) // 2)[len(dev) // 2]
    thr = max(min(mean + 0.15, 0.8), med + 2 * sigma)
    void = g[:nb] > thr
    seen = np.zeros(void.shape, bool)
    out = []
    for j0, i0 in zip(*np.nonzero(void)):
        if seen[j0, i0]:
            continue
        stack, members = [(j0, i0)], []
        seen[j0, i0] = True
        while stack:
            j, i = stack.pop()
            members.append((j, i))
            for jj, ii in ((j, i - 1), (j, i + 1), (j - 1, i), (j + 1, i)):
                if 0 <= ii < nx and 0 <= jj < nb and not seen[jj, ii] and void[jj, ii]:
                    seen[jj, ii] = True
                    stack.append((jj, ii))
        if len(members) >= 2:
            out.append((np.mean([i + 0.5 for _, i in members]), np.mean([j + 0.5 for j, _ in members])))
    return out  # centroids in cell units (x, y)


def rising(lists, times, dy, bound=True):
    """Greedy tracking (track_bubbles); returns the rising tracks' speeds [m/s]."""
    tracks = []
    for k, bs in enumerate(lists):
        dt = times[k] - times[k - 1] if k else 0.0
        jump = min(4.0, 1.0 + 0.15 * max(dt, 0.0) / dy) if bound else 4.0
        used = [False] * len(bs)
        for tr in tracks:
            if not tr["open"]:
                continue
            best, best_d = -1, float("inf")
            for b, (x, y) in enumerate(bs):
                if used[b]:
                    continue
                ddx, ddy = x - tr["x"], y - tr["y"]
                d = math.hypot(ddx, ddy)
                if ddy < -1 or d > jump:
                    continue
                if d < best_d:
                    best, best_d = b, d
            if best < 0:
                tr["open"] = False
                continue
            used[best] = True
            tr["x"], tr["y"] = bs[best]
            tr["t"] = times[k]
            tr["n"] += 1
        for b, (x, y) in enumerate(bs):
            if not used[b]:
                tracks.append(dict(x=x, y=y, y0=y, t0=times[k], t=times[k], n=1, open=True))
    return [(tr["y"] - tr["y0"]) * dy / (tr["t"] - tr["t0"]) for tr in tracks
            if tr["n"] >= 3 and tr["y"] - tr["y0"] >= 3 and tr["t"] > tr["t0"]]


def analyse(case_dir):
    name = os.path.basename(os.path.normpath(case_dir))
    # Every snapshot of fields.csv, as classify_regime takes them (a case writes its fields over
    # its steady window only).
    snaps = load(os.path.join(case_dir, "fields.csv"))
    times = [s[0] for s in snaps]
    dy = snaps[0][4]
    grids = [s[5] for s in snaps]
    lists = [voids(g) for g in grids]
    n = len(lists)
    rev_t = [times[-1] - t + times[0] for t in reversed(times)]
    speeds = rising(lists, times, dy)
    res = {"snapshots": n, "window": [times[0], times[-1]], "void_detections": sum(map(len, lists)),
           "rising_tracks": len(speeds), "chance_tracks": len(rising(lists[::-1], rev_t, dy)),
           "track_speeds_mm_s": sorted(round(v * 1e3, 1) for v in speeds),
           "old_fixed_4_cells": {"in_order": len(rising(lists, times, dy, bound=False)),
                                 "random_orders": []},
           "bounded_random_orders": []}
    for seed in (1, 2, 3):
        perm = np.random.default_rng(seed).permutation(n)
        shuffled = [lists[p] for p in perm]
        res["old_fixed_4_cells"]["random_orders"].append(len(rising(shuffled, times, dy, bound=False)))
        res["bounded_random_orders"].append(len(rising(shuffled, times, dy)))
    rng = np.random.default_rng(1)
    space = 0
    for g in grids:
        g = g.copy()
        nb = bed_rows(g)
        sub = g[:nb].ravel()
        rng.shuffle(sub)
        g[:nb] = sub.reshape(nb, g.shape[1])
        space += len(voids(g))
    res["void_detections_cells_shuffled"] = space
    h = n // 2
    res["rising_tracks_halves"] = [len(rising(lists[:h], times[:h], dy)),
                                   len(rising(lists[h:], times[h:], dy))]
    stack = np.array(grids)
    nb = bed_rows(stack.mean(axis=0))
    bands = [stack[:, int(a * nb):int(b * nb), :] for a, b in ((0.1, 0.3), (0.7, 0.9))]
    res["std_top_over_bottom"] = round(float(bands[1].std() / bands[0].std()), 3)
    bed = stack[:, :nb, :]
    res["column_means"] = [round(float(v), 4) for v in bed.mean(axis=(0, 1))]
    res["row_band_means_bottom_middle_top"] = [
        round(float(stack[:, int(a * nb):int(b * nb), :].mean()), 4)
        for a, b in ((0.0, 0.2), (0.4, 0.6), (0.8, 1.0))]
    return name, res


def main():
    out, dirs = sys.argv[1], sys.argv[2:]
    results = {}
    for d in dirs:
        name, res = analyse(d)
        results[name] = res
        print(name, {k: res[k] for k in ("rising_tracks", "chance_tracks", "void_detections",
                                         "void_detections_cells_shuffled", "rising_tracks_halves",
                                         "std_top_over_bottom")}, flush=True)
    with open(out, "w") as f:
        json.dump({"source": "field_analysis.py on the runs' fields.csv (not kept)",
                   "cases": results}, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    sys.exit(main())
