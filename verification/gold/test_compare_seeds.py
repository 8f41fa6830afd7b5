#!/usr/bin/env python3
"""compare_seeds.py on synthetic ensembles whose answer is known: a record whose seeds' mean
moved by ten times their scatter is SHIFT (Welch's t = 12.2, beyond the 95 % quantile 2.78 at
4 degrees of freedom), one whose seeds are another draw of the same scatter is consistent
(t = 0.61), a deterministic value that changed is DIFF and one that did not is same."""
import json
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import compare_seeds  # noqa: E402


def main():
    root = tempfile.mkdtemp()
    before = {"records": [
        {"record": "moved", "measured": [1.00, 1.01, 0.99], "tolerance": 0.05, "theory": 1.0,
         "error_kind": "relative"},
        {"record": "chaos", "measured": [1.00, 1.01, 0.99], "tolerance": 0.05, "theory": 1.0,
         "error_kind": "relative"},
        {"record": "outcome", "measured": [1.0, 1.0, 1.0], "tolerance": 0.0, "theory": 1.0,
         "error_kind": "absolute"},
        {"record": "flipped", "measured": [0.0, 0.0, 0.0], "tolerance": 0.0, "theory": 0.0,
         "error_kind": "absolute"}]}
    after = {"moved": [1.10, 1.11, 1.09], "chaos": [1.005, 1.015, 0.995],
             "outcome": [1.0, 1.0, 1.0], "flipped": [1.0, 1.0, 1.0]}
    dirs = []
    for k in range(3):
        d = os.path.join(root, f"seed{k + 1}")
        os.makedirs(d)
        with open(os.path.join(d, "results.json"), "w") as f:
            json.dump({"cases": [{"name": n, "measured": v[k]} for n, v in after.items()]}, f)
        dirs.append(d)
    before_file = os.path.join(root, "before.json")
    with open(before_file, "w") as f:
        json.dump(before, f)
    out = os.path.join(root, "out.json")
    compare_seeds.main([before_file, *dirs, "--json", out])
    got = {r["record"]: r for r in json.load(open(out))["records"]}
    expected = {"moved": "SHIFT", "chaos": "consistent", "outcome": "same", "flipped": "DIFF"}
    failures = [n for n, v in expected.items() if got[n]["verdict"] != v]
    for n, v in expected.items():
        print(("ok   " if n not in failures else "FAIL ") + f"{n}: {got[n]['verdict']}, expected {v}")
    if abs(got["moved"]["t"] - 12.247) > 1e-3 or abs(got["chaos"]["t"] - 0.612) > 1e-3:
        failures.append("t")
        print("FAIL t:", got["moved"]["t"], got["chaos"]["t"])
    if abs(got["moved"]["change_over_tolerance"] - 2.0) > 1e-9:
        failures.append("change_over_tolerance")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
