#!/usr/bin/env python3
"""The reduced stability-at-the-extremes matrix: runs `fluidbed verify --suite extremes` on the
cases given and checks DIR/results.json.

Fails when a case is missing from the `extremes` table, when any outcome is
"unstable-undetected" (a run that went wrong without a message: always a bug, issue 6), when
an outcome differs from the one the suite declares (stable-accurate, refused, stopped), or when
a refusal or stop does not carry the message fragment the suite declares for it (the key or
quantity that causes it), or when a case drifts off the gold record
(verification/gold/extremes.json).
Usage: check_extremes.py FLUIDBED DIR CASE...
"""
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "gold"))
import gold  # noqa: E402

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
        if e["expected_outcome"] in ("refused", "stopped"):
            # the suite declares the fragment the message must hold (the key or quantity)
            fragment = e.get("expected_message") or ""
            if not fragment:
                problems.append(f"{c}: expected {e['expected_outcome']} declares no message")
            elif fragment not in e["message"]:
                problems.append(f"{c}: the message does not name {fragment!r}: {e['message']!r}")
        print(f"{c:32s} {e['outcome']:20s} {e['message'][:110]}")
    if rc not in (0, 1):
        problems.append(f"fluidbed verify exited {rc}")
    # The gold record of the whole matrix (gold.py); this run holds some of its cases.
    with open(gold.gold_path("extremes", None), encoding="utf-8") as f:
        problems += gold.compare(res, json.load(f), subset=True)
    for p in problems:
        print("PROBLEM:", p)
    print(f"{len(cases)} extremes cases, {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
