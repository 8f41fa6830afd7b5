#!/usr/bin/env python3
"""`fluidbed verify --seeds 2` end to end on one quick case (rain-down-1.3, about 20 s a seed).

Checks the layout (OUT/seed-1/, OUT/seed-2/, each a one-realisation suite folder with its
seed; OUT/results.json the ensemble), that every ensemble record holds the per-seed values,
and recomputes each numeric record's mean, spread, 95 % interval and verdict independently of
the C++ (Student's t with 1 degree of freedom at 0.975: 12.7062, from the t tables). Then a
--rescore of the folder must give the same ensemble. Usage: check_verify_seeds.py FLUIDBED DIR
"""
import json
import math
import os
import shutil
import subprocess
import sys

T975_1DOF = 12.7062  # Student's t, 1 degree of freedom, 0.975 quantile
CASE = "rain-down-1.3"


def load(path):
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def deviation(r):
    m, t, kind = r.get("measured"), r.get("theory"), r.get("error_kind", "relative")
    if not all(isinstance(x, (int, float)) and math.isfinite(x) for x in (m, t)):
        return None
    if kind == "relative":
        return (m - t) / abs(t) if t else None
    return m - t if kind in ("absolute", "upper-bound") else None


def verdict(devs, tol, upper):
    n = len(devs)
    mean = sum(devs) / n
    sd = math.sqrt(sum((d - mean) ** 2 for d in devs) / (n - 1))
    hw = T975_1DOF * sd / math.sqrt(n)
    inside = mean < 0 if upper else abs(mean) <= tol
    dist = abs(mean) if upper else abs(tol - abs(mean))
    if sd == 0 or hw < dist:
        return ("pass" if inside else "fail"), mean, sd, hw
    return "undecided", mean, sd, hw


def main():
    exe, out = sys.argv[1], sys.argv[2]
    shutil.rmtree(out, ignore_errors=True)
    args = [exe, "verify", "--suite", "quick", "--only", CASE, "--seeds", "2", "--out", out]
    run = subprocess.run(args, capture_output=True, text=True, timeout=900)
    print(run.stdout[-3000:])
    problems = []
    if run.returncode not in (0, 1):
        print(run.stderr[-2000:])
        return print(f"verify --seeds exited {run.returncode}") or 1
    ens = load(os.path.join(out, "results.json"))
    if ens.get("realisations") != 2 or ens.get("seeds") != [1, 2]:
        problems.append(f"results.json: realisations {ens.get('realisations')}, seeds {ens.get('seeds')}")
    per = {}
    for s in (1, 2):
        res = load(os.path.join(out, f"seed-{s}", "results.json"))
        if res.get("realisations") != 1 or res.get("seed") != s:
            problems.append(f"seed-{s}/results.json: realisations {res.get('realisations')}, "
                            f"seed {res.get('seed')}")
        overrides = res["runs"][CASE]["overrides"]
        if f"particles.seed={s}" not in overrides:
            problems.append(f"seed-{s}: its run's overrides lack particles.seed={s}: {overrides}")
        per[s] = {r["name"]: r for r in res["cases"]}
    numeric = 0
    for r in ens["cases"]:
        name, e = r["name"], r["ensemble"]
        reals = [per[s].get(name) for s in (1, 2)]
        if None in reals:
            problems.append(f"{name}: not in both seeds' results")
            continue
        if e["measured"] != [x.get("measured") for x in reals]:
            problems.append(f"{name}: ensemble measured {e['measured']} differ from the seeds'")
        devs = [deviation(x) for x in reals]
        if None in devs:
            want = "pass" if all(x["pass"] for x in reals) else (
                "fail" if not any(x["pass"] for x in reals) else "undecided")
            if r["expected"] != "info" and r["verdict"] != want:
                problems.append(f"{name}: verdict {r['verdict']}, by its pass flags {want}")
            continue
        numeric += 1
        upper = r.get("error_kind") == "upper-bound"
        want, mean, sd, hw = verdict(devs, 0.0 if upper else r["tolerance"], upper)
        d = e["deviation"]
        close = lambda a, b: abs(a - b) <= 1e-9 * max(1.0, abs(b)) + 1e-4 * abs(b)
        if not (close(d["mean"], mean) and close(d["sd"], sd) and close(d["half_width"], hw)):
            problems.append(f"{name}: deviation {d}, recomputed mean {mean} sd {sd} hw {hw}")
        if r["expected"] != "info" and r["verdict"] != want:
            problems.append(f"{name}: verdict {r['verdict']}, recomputed {want}")
        if not close(r["measured"], sum(x["measured"] for x in reals) / 2):
            problems.append(f"{name}: measured {r['measured']} is not the seeds' mean")
    if numeric == 0:
        problems.append("no numeric record to recompute")
    if "realisations (particles.seed [1,2])" not in run.stdout:
        problems.append("the printed table does not name its realisations")
    # A rescore of the folder: the same ensemble.
    again = subprocess.run(args + ["--rescore"], capture_output=True, text=True, timeout=300)
    ens2 = load(os.path.join(out, "results.json"))
    if again.returncode not in (0, 1) or [r["ensemble"] for r in ens2["cases"]] != [
            r["ensemble"] for r in ens["cases"]]:
        problems.append(f"--rescore gave another ensemble (exit {again.returncode})")
    for p in problems:
        print("FAIL", p)
    print(f"{numeric} numeric records recomputed, {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
