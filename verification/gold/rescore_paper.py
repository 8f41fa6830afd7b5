#!/usr/bin/env python3
"""Re-scores the paper campaign's gold folder (verification/gold/paper-campaign/) with this
build and compares every verdict with the stored one.

    rescore_paper.py FLUIDBED [--gold DIR]

The finished cases (those with a case.json) are copied to a temporary folder and re-scored by
`fluidbed verify --suite paper --rescore --only ...`: the steady voidage from the stored time
series against the PBM as computed now, the regime from the stored detector verdict (the gold
keeps no fields.csv) against the PBM's regime, and the u_mb bracket of the group. A record whose
verdict (pass, expected) differs from the stored results.json, or whose measured or theory value
moved by more than 1e-9 relative, is a problem: a change to scoring or to the PBM that alters a
paper verdict fails here. Then the check is shown to bite: the same rescore of a copy whose
paper-air-5 time series reads its voidage 3 % high must turn that steady-voidage record (2 %
tolerance) into a failure. The gold's `campaign` (the wall and commit of the run that produced
the cases) must be recorded and survive the rescore; a results.json from before that block gives
its wall as the campaign's only where it is at least the longest case's (a rescore's seconds are
not a campaign). Exit status 1 on any problem.
"""
import argparse
import csv
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
REL_TOL = 1e-9  # the rescore reads the stored numbers back exactly; only code may move them


def finished_cases(gold):
    cases = os.path.join(gold, "cases")
    return sorted(c for c in os.listdir(cases) if os.path.isfile(os.path.join(cases, c, "case.json")))


def rescore(fluidbed, folder, cases):
    cmd = [fluidbed, "verify", "--suite", "paper", "--rescore", "--out", folder, "--only", *cases]
    run = subprocess.run(cmd, capture_output=True, text=True)
    if run.returncode != 0 and not os.path.exists(os.path.join(folder, "results.json")):
        sys.exit(f"rescore failed ({run.returncode}): {run.stderr[-2000:]}")
    with open(os.path.join(folder, "results.json"), encoding="utf-8") as f:
        return json.load(f)


def close(a, b):
    if a is None or b is None:
        return a is None and b is None
    if isinstance(a, float) and math.isnan(a):
        return isinstance(b, float) and math.isnan(b)
    return abs(a - b) <= REL_TOL * max(abs(a), abs(b), 1e-300)


def compare(stored, now):
    problems = []
    old = {r["name"]: r for r in stored["cases"]}
    new = {r["name"]: r for r in now["cases"]}
    for name in sorted(set(old) | set(new)):
        if name not in new:
            problems.append(f"{name}: stored, not rescored")
            continue
        if name not in old:
            problems.append(f"{name}: rescored, not stored")
            continue
        a, b = old[name], new[name]
        for key in ("pass", "expected"):
            if a.get(key) != b.get(key):
                problems.append(f"{name}: {key} {a.get(key)!r} stored, {b.get(key)!r} now")
        for key in ("measured", "theory"):
            if not close(a.get(key), b.get(key)):
                problems.append(f"{name}: {key} {a.get(key)!r} stored, {b.get(key)!r} now")
    return problems


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("fluidbed")
    ap.add_argument("--gold", default=os.path.join(HERE, "paper-campaign"))
    a = ap.parse_args()
    with open(os.path.join(a.gold, "results.json"), encoding="utf-8") as f:
        stored = json.load(f)
    cases = finished_cases(a.gold)
    failures = 0
    with tempfile.TemporaryDirectory() as tmp:
        copy = os.path.join(tmp, "gold")
        shutil.copytree(a.gold, copy)
        now = rescore(a.fluidbed, copy, cases)
        problems = compare(stored, now)
        # The campaign's wall (the run that produced the cases) must survive the rescore.
        if stored.get("campaign") != now.get("campaign"):
            problems.append(f"campaign {stored.get('campaign')!r} stored, {now.get('campaign')!r} now")
        elif not isinstance(stored.get("campaign"), dict):
            problems.append("the gold records no campaign (the run that produced its cases)")
        print(f"paper gold: {len(cases)} cases, {len(now['cases'])} records rescored, "
              f"{len(problems)} problem(s)")
        for p in problems:
            print("PROBLEM: " + p)
        failures += len(problems)

        # A results.json from before the campaign block: its wall is the campaign's only where it
        # ran the cases (at least the longest case's wall), never a rescore's seconds.
        longest = max(r["wall_s"] for r in stored["runs"].values())
        for wall, want in ((2.0, None), (longest + 1.0, longest + 1.0)):
            legacy = os.path.join(tmp, f"legacy-{wall:g}")
            shutil.copytree(a.gold, legacy)
            old = dict(stored, wall_s=wall)
            old.pop("campaign", None)
            old.pop("rescored", None)
            with open(os.path.join(legacy, "results.json"), "w", encoding="utf-8") as f:
                json.dump(old, f)
            got = rescore(a.fluidbed, legacy, cases).get("campaign")
            got_wall = got.get("wall_s") if isinstance(got, dict) else None
            ok = got_wall == want
            print(("ok   " if ok else "FAIL ") + f"an older results.json of wall {wall:g} s gives "
                  f"campaign wall {got_wall!r} (expected {want!r})")
            failures += not ok

        # The check bites: paper-air-5's voidage read 3 % high must fail its 2 % tolerance.
        shifted = os.path.join(tmp, "shifted")
        shutil.copytree(a.gold, shifted)
        ts = os.path.join(shifted, "cases", "paper-air-5", "timeseries.csv")
        with open(ts, newline="", encoding="utf-8") as f:
            rows = list(csv.reader(f))
        col = rows[0].index("eps_bed")
        for r in rows[1:]:
            r[col] = repr(float(r[col]) * 1.03)
        with open(ts, "w", newline="", encoding="utf-8") as f:
            csv.writer(f).writerows(rows)
        bad = compare(stored, rescore(a.fluidbed, shifted, cases))
        bites = any(p.startswith("paper-air-5/steady-voidage: pass") for p in bad)
        print(("ok   " if bites else "FAIL ") +
              f"a 3 % shift of paper-air-5's voidage turns its verdict: {bad[:3]}")
        failures += not bites
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
