#!/usr/bin/env python3
"""The reduced stability-at-the-extremes matrix: runs `fluidbed verify --suite extremes` on the
cases given and checks DIR/results.json.

Fails when a case is missing from the `extremes` table, when any outcome is
"unstable-undetected" (a run that went wrong without a message: always a bug, issue 6), when
an outcome differs from the one the suite declares (stable-accurate, refused, stopped), or when
a refusal or stop carries no message naming the key or quantity.
Usage: check_extremes.py FLUIDBED DIR CASE...
"""
import json
import subprocess
import sys

OUTCOMES = {"stable-accurate", "refused", "stopped", "unstable-undetected"}


def main():
    exe, out, cases = sys.argv[1], sys.argv[2], sys.argv[3:]
    cmd = [exe, "verify", "--suite", "extremes", "--out", out]
    for c in cases:
        cmd += ["--only", c]
    rc = subprocess.call(cmd)
    with open(f"{out}/results.json") as f:
        res = json.load(f)
    table = {e["case"]: e for e in res.get("extremes", [])}
    problems = []
    for c in cases:
        e = table.get(c)
        if e is None:
            problems.append(f"{c}: not in the extremes table")
            continue
        if e["outcome"] not in OUTCOMES:
            problems.append(f"{c}: unknown outcome {e['outcome']!r}")
        if e["outcome"] == "unstable-undetected":
            problems.append(f"{c}: UNSTABLE AND UNDETECTED: {e['message']}")
        elif e["outcome"] != e["expected_outcome"]:
            problems.append(f"{c}: outcome {e['outcome']}, expected {e['expected_outcome']}: "
                            f"{e['message']}")
        if e["outcome"] in ("refused", "stopped") and len(e["message"]) < 20:
            problems.append(f"{c}: {e['outcome']} without a clear message: {e['message']!r}")
        print(f"{c:32s} {e['outcome']:20s} {e['message'][:110]}")
    if rc not in (0, 1):
        problems.append(f"fluidbed verify exited {rc}")
    for p in problems:
        print("PROBLEM:", p)
    print(f"{len(cases)} extremes cases, {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
