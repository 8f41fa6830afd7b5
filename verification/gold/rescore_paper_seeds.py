#!/usr/bin/env python3
"""The paper campaign's gold under the realisations rules: every record's verdict with the
number of realisations it rests on.

    rescore_paper_seeds.py FLUIDBED OUT [--json FILE]

The paper gold holds one realisation of each case (seed 1, paper-campaign/cases/) and, for six
cases, a second (seed 2, paper-campaign/probes/<case>-seed2/: the same case, particles.seed=2).
Those six are re-scored together by `fluidbed verify --suite paper --seeds 1,2 --rescore`
(OUT/seed-1/, OUT/seed-2/, OUT/results.json): their records get the ensemble verdict of two
realisations (the 95 % interval of the mean deviation, Student's t with 1 degree of freedom:
wide, so most of them are undecided). Every other record keeps its one-realisation verdict from
the gold's results.json, labelled n = 1. Prints one row per record (n, verdict, expected,
whether that contradicts the expectation) and writes them to FILE.
"""
import argparse
import json
import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
GOLD = os.path.join(HERE, "paper-campaign")
# The probes that are the same case at seed 2 (not another configuration of it).
SEED2 = {"paper-air-6.5": "paper-air-6.5-seed2", "paper-air-7": "paper-air-7-seed2",
         "paper-water-1.2": "paper-water-1.2-seed2", "paper-water-1.5": "paper-water-1.5-seed2",
         "paper-water-4": "paper-water-4-seed2",
         "paper-water-step-1.2-1.5": "paper-water-step-1.5-seed2"}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("fluidbed")
    ap.add_argument("out")
    ap.add_argument("--json")
    args = ap.parse_args(argv)
    shutil.rmtree(args.out, ignore_errors=True)
    for case, probe in SEED2.items():
        for seed, src in ((1, os.path.join(GOLD, "cases", case)),
                          (2, os.path.join(GOLD, "probes", probe))):
            with open(os.path.join(src, "case.json"), encoding="utf-8") as f:
                if json.load(f)["case"] != case:
                    sys.exit(f"{src} is not a run of {case}")
            shutil.copytree(src, os.path.join(args.out, f"seed-{seed}", "cases", case))
    cmd = [args.fluidbed, "verify", "--suite", "paper", "--seeds", "1,2", "--rescore",
           "--out", args.out] + [x for c in SEED2 for x in ("--only", c)]
    run = subprocess.run(cmd, capture_output=True, text=True)
    if not os.path.exists(os.path.join(args.out, "results.json")):
        sys.exit(f"rescore failed ({run.returncode}): {run.stderr[-2000:]}")
    with open(os.path.join(args.out, "results.json"), encoding="utf-8") as f:
        ens = {r["name"]: r for r in json.load(f)["cases"] if r["case"] in SEED2}
    with open(os.path.join(GOLD, "results.json"), encoding="utf-8") as f:
        gold = json.load(f)
    rows = []
    for r in gold["cases"]:
        e = ens.get(r["name"])
        if e is not None:
            d = e["ensemble"].get("deviation") or {}
            row = {"name": r["name"], "n": e["ensemble"]["n"], "seeds": e["ensemble"]["seeds"],
                   "verdict": e["verdict"], "values": e["ensemble"]["measured"],
                   "deviation_mean": d.get("mean"), "deviation_half_width": d.get("half_width"),
                   "n_to_decide": e["ensemble"]["n_to_decide"]}
        else:
            row = {"name": r["name"], "n": 1, "seeds": [1], "verdict":
                   "pass" if r["pass"] else "fail", "values": [r.get("measured")]}
        row["expected"] = r.get("expected")
        exp = row["expected"]
        rng = r.get("expected_range")
        mean = (sum(v for v in row["values"] if isinstance(v, (int, float))) /
                max(1, sum(isinstance(v, (int, float)) for v in row["values"])))
        within = isinstance(rng, list) and len(rng) == 2 and rng[0] <= mean <= rng[1]
        row["contradicts"] = (exp == "pass" and row["verdict"] == "fail") or (
            exp in ("fail", "scatter") and not within and row["verdict"] != "pass")
        rows.append(row)
    print(f"{'record':52s} {'n':>2s} {'verdict':10s} {'expected':9s} note")
    for row in rows:
        note = "CONTRADICTS its expectation" if row["contradicts"] else ""
        if row["verdict"] == "undecided" and row.get("n_to_decide", -1) > 0:
            note += f"about {row['n_to_decide']} realisations would decide it"
        print(f"{row['name']:52s} {row['n']:2d} {row['verdict']:10s} {str(row['expected']):9s} {note}")
    counts = {}
    for row in rows:
        counts[(row["n"], row["verdict"])] = counts.get((row["n"], row["verdict"]), 0) + 1
    print("; ".join(f"n = {n}: {c} {v}" for (n, v), c in sorted(counts.items())),
          f"; {sum(r['contradicts'] for r in rows)} contradict their expectation")
    if args.json:
        with open(args.json, "w", encoding="utf-8") as f:
            json.dump({"note": __doc__.split("\n\n")[2].replace("\n", " "), "records": rows}, f,
                      indent=1)
            f.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
