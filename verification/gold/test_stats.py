#!/usr/bin/env python3
"""stats.py against the t tables (NIST/SEMATECH e-Handbook 1.3.6.7.2; Abramowitz & Stegun
Table 26.10): quantiles at 0.975, 0.995 and 0.9995 to 4 significant digits, the CDF's
symmetry, and a prediction interval that holds its stated coverage on normal draws."""
import os
import random
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import stats  # noqa: E402

TABLE = [  # (p, dof, t)
    (0.975, 1, 12.706), (0.975, 2, 4.303), (0.975, 7, 2.365), (0.975, 30, 2.042),
    (0.995, 1, 63.657), (0.995, 7, 3.499), (0.995, 20, 2.845),
    (0.9995, 7, 5.408), (0.9995, 10, 4.587), (0.9995, 120, 3.373)]


def main():
    failures = []
    for p, dof, t in TABLE:
        got = stats.t_quantile(p, dof)
        ok = abs(got - t) <= 6e-4 * t
        print(("ok   " if ok else "FAIL ") + f"t_{p}({dof}) = {got:.5g}, table {t}")
        if not ok:
            failures.append((p, dof))
    for dof in (1, 3, 9.5):
        s = stats.t_cdf(1.3, dof) + stats.t_cdf(-1.3, dof)
        if abs(s - 1.0) > 1e-12:
            failures.append(("symmetry", dof))
    # Coverage: 8 draws from N(0, 1), the 1 - alpha interval of a 9th; alpha = 0.05 over 4000
    # trials: 200 misses expected, sd 14; accept 150-250.
    rng = random.Random(7)
    misses = 0
    for _ in range(4000):
        xs = [rng.gauss(0, 1) for _ in range(8)]
        m, sd = stats.mean_sd(xs)
        if abs(rng.gauss(0, 1) - m) > stats.prediction_half_width(sd, 8, 0.05):
            misses += 1
    ok = 150 <= misses <= 250
    print(("ok   " if ok else "FAIL ") + f"prediction interval at 95 %: {misses} of 4000 outside (200 expected)")
    if not ok:
        failures.append("coverage")
    print(f"{len(failures)} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
