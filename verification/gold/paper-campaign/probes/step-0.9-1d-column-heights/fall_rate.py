#!/usr/bin/env python3
"""The surface's fall after the step 1.2 -> 0.9 mm/s, fitted from a stored time series.

    fall_rate.py [--fraction F] SERIES T_STEP [SERIES T_STEP ...]

As the suite's step record does (surface-speed-from-steady): eps1 the mean eps_bed over the 2 s
before the step, the predicted change dH = H1 ((1 - eps1)/(1 - eps_eq(0.9 mm/s)) - 1) with the
Di Felice PBM's eps_eq = 0.49509 at the water runs' eps0, and a straight line through
bed_height from 0.04 s after the step to where the bed has made F of dH (default 0.8, the
paper case's). Prints eps1, the bed height at the step, the slope [mm/s] and the fit's length.
Used for the tables of ../../README.md ("The bed's height, tested").
"""
import argparse
import csv

import numpy as np

EPS_EQ_U2 = 0.4950948451650151  # fluidbed theory, water-glass, eps0 0.4409, U = 0.9 mm/s


def load(path):
    rows = list(csv.DictReader(open(path)))
    col = lambda k: np.array([float(r[k]) for r in rows])  # noqa: E731
    return col("t"), col("bed_height"), col("eps_bed")


def fall(path, t_step, fraction):
    t, H, eps = load(path)
    eps1 = eps[(t > t_step - 2) & (t <= t_step)].mean()
    H1 = H[np.argmin(abs(t - t_step))]
    dH = H1 * ((1 - eps1) / (1 - EPS_EQ_U2) - 1)
    after = np.where(t > t_step)[0]
    end = next((i for i in after if (H[i] - H1) / dH >= fraction), after[-1])
    k = (t > t_step + 0.04) & (t <= t[end])
    return eps1, H1, np.polyfit(t[k], H[k], 1)[0], t[end] - t_step


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--fraction", type=float, default=0.8)
    ap.add_argument("pairs", nargs="+")
    a = ap.parse_args()
    for path, t_step in zip(a.pairs[::2], a.pairs[1::2]):
        eps1, H1, slope, length = fall(path, float(t_step), a.fraction)
        print(f"{path}: eps1 {eps1:.4f}, H {H1 * 1e3:.2f} mm, fall {slope * 1e3:+.4f} mm/s "
              f"over {length:.1f} s")


if __name__ == "__main__":
    main()
