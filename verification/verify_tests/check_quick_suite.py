#!/usr/bin/env python3
"""Runs `fluidbed verify --suite quick --out DIR` and checks DIR/results.json.

Fails when the harness breaks (the command crashes, a case fails to run, a key is missing, a
scenario is absent), when a record's pass flag differs from the outcome one realisation is
expected to score, or when a measured value is off the gold ensemble
(verification/gold/quick.json, gold.py: the prediction interval of one new realisation at
0.5 % false alarms per run over all records; re-bless from a --seeds run with a reason when a
change is intended). The outcome one realisation scores is the gold's `one_seed` (what the
numbers say: pass or fail, or either where the prediction interval of its deviation straddles
the tolerance, a scatter-limited record); a bounded expected failure (`expected` fail) must
fail within its range. Usage: check_quick_suite.py FLUIDBED DIR [VERIFY_ARG...] (further
arguments go to `fluidbed verify`, e.g. --set particles.seed=11 for another realisation).
"""
import json
import math
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "gold"))
import gold  # noqa: E402

REQUIRED = ["name", "scenario", "quantity", "measured", "theory", "paper", "error", "tolerance",
            "tolerance_reason", "pass", "expected", "wall_s", "run"]
RUN_KEYS = ["scene", "commit", "dt", "coupling_interval", "voidage_method", "closure", "wall_s"]
SCENARIOS = {"step-change", "steady-expansion", "regime", "rain-down", "fluidization-curve"}


def main():
    exe, out, extra = sys.argv[1], sys.argv[2], sys.argv[3:]
    rc = subprocess.call([exe, "verify", "--suite", "quick", "--out", out, *extra])
    if rc not in (0, 1):
        print(f"fluidbed verify exited {rc}: a case failed to run")
        return 1
    with open(f"{out}/results.json") as f:
        res = json.load(f)
    problems = []
    cases = res.get("cases")
    if not isinstance(cases, list) or not cases:
        return print("results.json: no cases") or 1
    with open(gold.gold_path("quick", None), encoding="utf-8") as f:
        gold_record = json.load(f)
    for r in cases:
        for k in REQUIRED:
            if k not in r:
                problems.append(f"{r.get('name')}: missing key {k}")
        if r.get("quantity") == "run":
            problems.append(f"{r.get('name')}: case failed to run: {r.get('run_error', '')[-300:]}")
            continue
        for k in RUN_KEYS:
            if k not in r.get("run", {}):
                problems.append(f"{r.get('name')}: run info lacks {k}")
        for k in ("measured", "theory", "error", "tolerance"):
            v = r.get(k)
            if not isinstance(v, (int, float)) or not math.isfinite(v):
                problems.append(f"{r.get('name')}: {k} = {v!r} is not a finite number")
        expected = r.get("expected")
        one_seed = gold_record["records"].get(r["name"], {}).get("one_seed")
        if expected == "info":
            if not r.get("tolerance_reason", "").startswith("not scored"):
                problems.append(f"{r['name']}: informational without saying why it is not scored")
        elif expected == "fail":
            # a bounded expected failure: held to expected_range while it fails (one that
            # passes is an improvement)
            lo_hi, m = r.get("expected_range"), r.get("measured")
            if not r.get("expected_reason") or not (isinstance(lo_hi, list) and len(lo_hi) == 2):
                problems.append(f"{r['name']}: expected fail without a reason and a range")
            elif r.get("pass"):
                print(f"IMPROVED: {r['name']} passes but is declared expected fail"
                      f" (measured {m}, theory {r.get('theory')}); update its expectation")
            elif not (isinstance(m, (int, float)) and lo_hi[0] <= m <= lo_hi[1]):
                problems.append(f"{r['name']}: measured {m!r} is off its expected-fail range "
                                f"{lo_hi} ({r.get('expected_reason')})")
            else:
                print(f"EXPECTED FAIL: {r['name']}: measured {m} within {lo_hi}")
        elif one_seed == "either":
            print(f"SCATTER-LIMITED (the gold ensemble's one-realisation interval straddles the "
                  f"tolerance): {r['name']}: measured {r.get('measured')}, "
                  f"{'pass' if r.get('pass') else 'fail'} at this seed")
        elif one_seed is None and expected == "scatter":
            # no ensemble verdict for it: the suite's own scatter range
            lo_hi, m = r.get("expected_range"), r.get("measured")
            if not (isinstance(lo_hi, list) and len(lo_hi) == 2 and isinstance(m, (int, float))
                    and lo_hi[0] <= m <= lo_hi[1]):
                problems.append(f"{r['name']}: measured {m!r} is off its scatter range {lo_hi}")
        else:
            want = one_seed == "pass" if one_seed in ("pass", "fail") else expected == "pass"
            if bool(r.get("pass")) != want:
                problems.append(f"{r['name']}: pass = {r.get('pass')} but one realisation is "
                                f"expected to {'pass' if want else 'fail'} (gold one_seed "
                                f"{one_seed}, expected {expected}; measured {r.get('measured')},"
                                f" theory {r.get('theory')}, error {r.get('error')}, tolerance "
                                f"{r.get('tolerance')})")
    # The gold record: every measured value within the gold ensemble's prediction interval.
    problems += gold.compare(res, gold_record)
    if gold_record.get("schema_version") == 2:
        print("gold: " + gold.seeds_note(res, gold_record))
    seen = {r.get("scenario") for r in cases}
    for s in SCENARIOS - seen:
        problems.append(f"scenario {s} absent")
    for p in problems:
        print("PROBLEM:", p)
    print(f"{len(cases)} records, {sum(bool(r.get('pass')) for r in cases)} pass, "
          f"{len(problems)} problems, wall {res.get('wall_s', 0):.0f} s")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
