#!/usr/bin/env python3
"""closures.py on synthetic runs whose errors are known exactly (reference: the record's own
tolerance, error over tolerance > 1 fails; a seed file whose worst realisation reaches 1.5):
a failure within the default closure's seed scatter is marked so, one beyond it is not."""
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
    for label, ok in checks:
        print(("ok   " if ok else "FAIL ") + label)
    return 0 if all(ok for _, ok in checks) else 1


if __name__ == "__main__":
    sys.exit(main())
