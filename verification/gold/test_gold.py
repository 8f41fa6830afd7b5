#!/usr/bin/env python3
"""gold.py's comparison on synthetic results whose drift is known exactly (reference: the band
rule in gold.py: a quarter of the record's tolerance, or a scatter-limited record's range). Each case must give the stated number of
problems; the committed gold files must be readable and name a reason and a commit."""
import copy
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import gold  # noqa: E402


def record(name, measured, theory, tol, kind="relative", **extra):
    return dict(name=name, measured=measured, theory=theory, tolerance=tol, error_kind=kind,
                **{"pass": True}, **extra)


def main():
    base = {"suite": "quick", "commit": "abc", "cases": [
        record("a/rel", 1.0, 1.0, 0.04),          # band 0.01
        record("b/abs", 0.5, 0.4, 0.2, "absolute"),  # band 0.05
        record("c/bound", -8.0, 0.0, 0.0, "upper-bound"),  # band 2
        record("d/none", None, 1.0, 0.1),          # must stay null
        record("f/scatter", 0.04, 0.035, 0.1, expected="scatter",
               expected_range=[0.03, 0.05]),      # held to its range, not a band
    ]}
    g = {"records": {}}
    for r in base["cases"]:
        band, why = gold.band_of(r)
        g["records"][r["name"]] = {"measured": r["measured"], "band": band, "band_reason": why}
        if gold.range_of(r) is not None:
            g["records"][r["name"]]["range"] = gold.range_of(r)
    failures = []

    def expect(label, results, n, subset=False):
        got = gold.compare(results, g, subset)
        ok = len(got) == n
        print(("ok   " if ok else "FAIL ") + f"{label}: {len(got)} problem(s), expected {n}: {got}")
        if not ok:
            failures.append(label)

    expect("identical", base, 0)
    for name, value, n in (("a/rel", 1.0099, 0), ("a/rel", 1.0101, 1), ("b/abs", 0.451, 0),
                           ("b/abs", 0.56, 1), ("c/bound", -6.5, 0), ("c/bound", -5.5, 1),
                           ("d/none", 1.0, 1), ("f/scatter", 0.031, 0),
                           ("f/scatter", 0.0499, 0), ("f/scatter", 0.0501, 1),
                           ("f/scatter", 0.029, 1)):
        moved = copy.deepcopy(base)
        next(r for r in moved["cases"] if r["name"] == name)["measured"] = value
        expect(f"{name} -> {value}", moved, n)
    fewer = copy.deepcopy(base)
    fewer["cases"].pop()
    expect("a record gone", fewer, 1)
    expect("a record gone, subset run", fewer, 0, subset=True)
    more = copy.deepcopy(base)
    more["cases"].append(record("e/new", 1.0, 1.0, 0.1))
    expect("a new record", more, 1)
    for suite in ("quick", "extremes"):
        with open(gold.gold_path(suite, None), encoding="utf-8") as f:
            committed = json.load(f)
        ok = committed.get("reason") and committed.get("commit") and committed["records"]
        print(("ok   " if ok else "FAIL ") + f"committed gold {suite}: "
              f"{len(committed['records'])} records, reason {committed.get('reason')!r}")
        if not ok:
            failures.append(suite)
    print(f"{len(failures)} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
