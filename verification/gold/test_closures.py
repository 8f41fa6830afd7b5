#!/usr/bin/env python3
"""closures.py on synthetic runs whose errors are known exactly (reference: the record's own
tolerance, error over tolerance > 1 fails; a seed file whose worst realisation reaches 1.5):
a failure within the default closure's seed scatter is marked so, one beyond it is not; and the
stored closures.json accounts for every failure (an expectation that holds it, or an open entry)."""
import json
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import closures  # noqa: E402


def run_dir(root, closure, values):
    d = os.path.join(root, closure)
    os.makedirs(d)
    cases = [dict(name=n, measured=m, theory=1.0, tolerance=0.04, error_kind="relative",
                  expected="pass", **{"pass": abs(m - 1) <= 0.04}) for n, m in values.items()]
    with open(os.path.join(d, "results.json"), "w") as f:
        json.dump({"suite": "quick", "closure": closure, "cases": cases}, f)
    return d


def main():
    root = tempfile.mkdtemp()
    a = run_dir(root, "one", {"good": 1.01, "noisy": 1.05, "bad": 1.02})
    b = run_dir(root, "two", {"good": 1.00, "noisy": 1.02, "bad": 1.10})
    seeds = os.path.join(root, "seeds.json")
    with open(seeds, "w") as f:  # the default closure's seeds reached 1.5 x tolerance on noisy
        json.dump({"records": [{"record": "noisy", "error_over_tolerance": [0.5, 1.5]},
                               {"record": "bad", "error_over_tolerance": [0.2, 0.4]}]}, f)
    out = os.path.join(root, "c.json")
    closures.main([a, b, "--seeds", seeds, "--json", out])
    got = json.load(open(out))["records"]
    checks = [
        ("one/noisy fails within the seed scatter",
         got["one"]["noisy"]["pass"] is False and got["one"]["noisy"]["within_seed_scatter"]),
        ("two/bad fails beyond it", got["two"]["bad"]["pass"] is False
         and not got["two"]["bad"]["within_seed_scatter"]),
        ("two/bad error over tolerance 2.5", abs(got["two"]["bad"]["error_over_tolerance"] - 2.5) < 1e-9),
        ("one/good passes", got["one"]["good"]["pass"] is True),
    ]
    # unexplained(): a failure is accounted for by a range that holds it or an open entry.
    doc = {"records": {"x": {
        "held": {"pass": False, "expected": "fail", "expected_range": [1.0, 1.2], "measured": 1.1},
        "off": {"pass": False, "expected": "fail", "expected_range": [1.0, 1.2], "measured": 1.3},
        "open": {"pass": False, "expected": "pass", "measured": 2.0},
        "bare": {"pass": False, "expected": "pass", "measured": 2.0},
        "info": {"pass": False, "expected": "info", "measured": 2.0}}},
        "open": [{"closure": "x", "record": "open", "why": "cause not established"}]}
    left = sorted(r for _, r, _ in closures.unexplained(doc))
    checks.append(("unexplained: the off-range and the bare failure only", left == ["bare", "off"]))
    # The stored measurement: every failure of every closure is accounted for (issue 13:
    # expectations for all seven closures).
    with open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "closures.json")) as f:
        stored = json.load(f)
    missing = closures.unexplained(stored)
    for c, r, why in missing:
        print(f"     closures.json: {c} {r}: {why}")
    checks.append(("closures.json: every failure has an expectation or an open entry",
                   not missing))
    checks.append(("closures.json: all seven closures", len(stored.get("records", {})) == 7))
    # Issue 13's "expectations exist for all seven closures": an open entry (a failure without
    # a tested cause) may stand while it is investigated, not in the stored measurement.
    for o in stored.get("open", []):
        print(f"     closures.json open: {o.get('closure')} {o.get('record')}")
    checks.append(("closures.json: no record open (each failure has its expectation)",
                   not stored.get("open")))
    for label, ok in checks:
        print(("ok   " if ok else "FAIL ") + label)
    return 0 if all(ok for _, ok in checks) else 1


if __name__ == "__main__":
    sys.exit(main())
