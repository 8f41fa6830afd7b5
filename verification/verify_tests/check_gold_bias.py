#!/usr/bin/env python3
"""The ensemble gold catches a bias of the physics, and says how strongly (issue 39).

Runs the quick suite's glass-column at particles.seed = 12 (outside the gold's seeds, so an
independent realisation) with the fluid's viscosity 10 % high (material.mu 1.43e-3 against the
scenes' 1.3e-3 Pa s: a Stokes-regime drag 10 % up), and compares it with the gold ensemble
(verification/gold/quick.json, gold.py: the prediction interval of one new realisation at the
gold's false-alarm rate). Reference for the expected move of each record: the PBM itself, whose
value for that record moves by delta = theory(biased) - theory(gold) (the record's own
theory, computed by the run at its own eps0); a solver that follows the PBM moves with it. The
test fails unless some record's delta exceeds 1.5 times its critical difference (the bias is
within the gold's stated power) and every such record is flagged. Prints delta over the
critical difference per record: the detection power at one realisation.
Usage: check_gold_bias.py FLUIDBED DIR
"""
import json
import os
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "gold"))
import gold  # noqa: E402

CASE = "glass-column"
SEED = 12
MU_BIASED = 1.3e-3 * 1.10  # the water-glass scene's mu, 10 % high [Pa s]
CAUGHT_AT = 1.5  # a record whose expected move exceeds this many critical differences


def main():
    exe, out = sys.argv[1], sys.argv[2]
    shutil.rmtree(out, ignore_errors=True)
    with open(gold.gold_path("quick", None), encoding="utf-8") as f:
        g = json.load(f)
    if g.get("schema_version") != 2:
        return print("quick.json is not an ensemble gold") or 1
    if SEED in (g.get("seeds") or []):
        return print(f"seed {SEED} is one of the gold's {g['seeds']}: not independent") or 1
    rc = subprocess.call([exe, "verify", "--suite", "quick", "--only", CASE, "--out", out,
                          "--set", f"particles.seed={SEED}", "--set", f"material.mu={MU_BIASED}"])
    if rc not in (0, 1):
        return print(f"fluidbed verify exited {rc}") or 1
    with open(os.path.join(out, "results.json"), encoding="utf-8") as f:
        res = json.load(f)
    flagged = {p.split(":")[0] for p in gold.compare(res, g, subset=True)}
    alpha = gold._alpha(g)  # per record; split over its tests (measured, deviation)
    problems, detectable = [], 0
    print(f"{'record':44s} {'theory shift':>13s} {'critical':>10s} {'ratio':>6s} flagged")
    for r in res["cases"]:
        rec = g["records"].get(r["name"])
        if rec is None or not rec.get("measured_everywhere"):
            continue
        delta = r["theory"] - rec["theory"]
        crit = gold.ensemble_critical(rec, alpha / len(gold._tests(rec)), 1)
        ratio = abs(delta) / crit
        hit = r["name"] in flagged
        print(f"{r['name']:44s} {delta:+13.4g} {crit:10.4g} {ratio:6.2f} {'yes' if hit else 'no'}")
        if ratio > CAUGHT_AT:
            detectable += 1
            if not hit:
                problems.append(f"{r['name']}: its PBM value moved {ratio:.2f} critical "
                                "differences and the gold comparison did not flag it")
    if detectable == 0:
        problems.append(f"no record of {CASE} moves beyond {CAUGHT_AT} critical differences "
                        "under a 10 % viscosity bias: the check has no power here")
    for p in problems:
        print("PROBLEM:", p)
    print(f"{detectable} records beyond {CAUGHT_AT} critical differences, {len(flagged)} flagged,"
          f" {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
