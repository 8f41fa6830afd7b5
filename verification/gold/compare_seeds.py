#!/usr/bin/env python3
"""Whether a change moved a suite's records or only their realisation: the records of runs at
several seeds of the changed solver against the seeds of the solver before (scatter.py's --json
file), record by record, by Welch's t-test on the two means at 95 %.

    compare_seeds.py BEFORE_SEEDS_JSON RESULTS_DIR [RESULTS_DIR ...] [--json FILE]

Per record: the mean and standard deviation of each ensemble, Welch's t and its degrees of
freedom, the change of the mean over the record's tolerance (in the record's own terms), and
  consistent   |t| below the two-sided 95 % quantile: the ensembles do not tell the solvers
               apart (a new realisation, not a regression);
  SHIFT        beyond it: the mean moved by more than the seeds' scatter explains;
  same / DIFF  no scatter on either side (outcomes, deterministic values): equal or not.
Exit 0 always (a measurement); the caller decides (gold README: re-blessing on a change of
the numerics).
"""
import argparse
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from gold import _num, load_results  # noqa: E402
from stats import mean_sd, t_quantile, welch  # noqa: E402

def t95(dof):
    """The two-sided 95 % quantile of Student's t at `dof` degrees of freedom (real)."""
    return t_quantile(0.975, dof)


def tolerance_scale(rec):
    tol, th = rec.get("tolerance"), rec.get("theory")
    if not _num(tol) or tol == 0:
        return None
    if rec.get("error_kind", "relative") == "relative":
        return tol * abs(th) if _num(th) and th != 0 else None
    return tol


def compare(before, after_runs):
    """before: scatter.py's records; after_runs: {record: [measured, ...]}. Rows of dicts."""
    rows = []
    for rec in before["records"]:
        name = rec["record"]
        a = [m for m in rec.get("measured", []) if _num(m)]
        b = [m for m in after_runs.get(name, []) if _num(m)]
        if len(a) < 2 or len(b) < 2:
            rows.append({"record": name, "verdict": "too few seeds", "before": a, "after": b})
            continue
        (ma, sa), (mb, sb) = mean_sd(a), mean_sd(b)
        w = welch(a, b)
        scale = tolerance_scale(rec)
        row = {"record": name, "before": a, "after": b, "mean_before": ma, "sd_before": sa,
               "mean_after": mb, "sd_after": sb,
               "change_over_tolerance": (mb - ma) / scale if scale else None}
        if w is None:
            row["verdict"] = "same" if ma == mb else "DIFF"
        else:
            t, dof = w
            row.update(t=t, dof=dof, t95=t95(dof))
            row["verdict"] = "consistent" if abs(t) < t95(dof) else "SHIFT"
        rows.append(row)
    return rows


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("before")
    ap.add_argument("dirs", nargs="+")
    ap.add_argument("--json")
    a = ap.parse_args(argv)
    with open(a.before) as f:
        before = json.load(f)
    after = {}
    for d in a.dirs:
        for c in load_results(d).get("cases", []):
            after.setdefault(c["name"], []).append(c.get("measured"))
    rows = compare(before, after)
    for r in rows:
        if "mean_before" not in r:
            print(f"{r['record']:50s} {r['verdict']}")
            continue
        cot = r["change_over_tolerance"]
        t = f"t {r['t']:+6.2f} (95 %: {r['t95']:.2f})" if "t" in r else " " * 22
        print(f"{r['record']:50s} {r['mean_before']:.6g} +- {r['sd_before']:.2g} -> "
              f"{r['mean_after']:.6g} +- {r['sd_after']:.2g}  {t}  "
              f"change/tol {cot:+.3f}  {r['verdict']}" if cot is not None else
              f"{r['record']:50s} {r['mean_before']:.6g} -> {r['mean_after']:.6g}  {t}  {r['verdict']}")
    shifted = [r["record"] for r in rows if r["verdict"] in ("SHIFT", "DIFF")]
    print(f"{len(rows)} records, {len(shifted)} shifted: {', '.join(shifted) or 'none'}")
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"before": a.before, "after": a.dirs, "records": rows}, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
