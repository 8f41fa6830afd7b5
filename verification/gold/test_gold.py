#!/usr/bin/env python3
"""gold.py's comparison on synthetic results whose drift is known exactly (reference: the band
rule in gold.py: a quarter of the record's tolerance, or a scatter-limited record's range). Each case must give the stated number of
problems; the committed gold files must be readable and name a reason and a commit.

The ensemble gold (schema 2): a hand-computed prediction interval (5 numeric records, false
alarms 0.005 per run: alpha 0.001 per record; t_{0.9995, 7} = 5.408 from the t tables, so a
one-seed value is off beyond 5.408 x 1.0607 s = 5.736 s), the floor of a record whose seeds
agree, nulls, a --seeds run by Welch's test, the false-alarm rate of an unchanged solver on
simulated normal realisations (33 records: at most 1 % of runs flagged) and the detection of a
bias of 12 standard deviations at one seed."""
import copy
import json
import os
import random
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
    failures += ensemble_checks()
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


def ensemble_gold(records, false_alarm=gold.FALSE_ALARM):
    """An ensemble gold from {name: (values, tolerance scale)}."""
    out = {}
    for name, (vals, scale) in records.items():
        num = [v for v in vals if v is not None]
        m, sd = (gold.stats.mean_sd(num) if num else (None, None))
        out[name] = {"n": len(vals), "seeds": list(range(1, len(vals) + 1)), "values": vals,
                     "mean": m, "sd": sd, "tolerance_scale": scale,
                     "sd_floor": gold.SD_FLOOR * scale if scale else 1e-9,
                     "measured_everywhere": len(num) == len(vals), "measured_nowhere": not num}
    return {"schema_version": 2, "seeds": list(range(1, 9)), "false_alarm": false_alarm,
            "records": out}


def one_seed(values, seed=11):
    return {"suite": "quick", "realisations": 1, "seed": seed,
            "cases": [{"name": k, "measured": v} for k, v in values.items()]}


def ensemble_checks():
    failures = []

    def expect(label, got, n):
        ok = len(got) == n
        print(("ok   " if ok else "FAIL ") + f"ensemble {label}: {len(got)} problem(s), expected {n}: {got}")
        if not ok:
            failures.append(label)

    s = 0.01
    base = [1.0 + s * z for z in (-1.5, -1.0, -0.5, 0.0, 0.0, 0.5, 1.0, 1.5)]
    m, sd = gold.stats.mean_sd(base)  # 1.0, sd 0.01 x sqrt(7/7) ...
    crit = 5.408 * sd * (1 + 1 / 8) ** 0.5
    g = ensemble_gold({"a": (base, 0.5), "b": ([0.3] * 8, 0.1), "c": ([None] * 8, None),
                       "d": (base, 0.5), "e": (base, 0.5), "f": (base, 0.5)})
    vals = {"a": 1.0, "b": 0.3, "c": None, "d": 1.0, "e": 1.0, "f": 1.0}
    expect("unchanged", gold.compare(one_seed(vals), g), 0)
    for label, change, n in (("a inside", {"a": m + 0.995 * crit}, 0),
                             ("a outside", {"a": m + 1.005 * crit}, 1),
                             ("a low outside", {"a": m - 1.005 * crit}, 1),
                             # b: the seeds agree; held to 0.01 x scale 0.1 = 0.001 as its sd
                             ("b within its floor", {"b": 0.3 + 0.99 * 5.408 * 0.001 * 1.0607}, 0),
                             ("b beyond its floor", {"b": 0.3 + 1.01 * 5.408 * 0.001 * 1.0607}, 1),
                             ("c measured", {"c": 0.5}, 1), ("a not measured", {"a": None}, 1)):
        moved = dict(vals, **change)
        expect(label, gold.compare(one_seed(moved), g), n)
    # A --seeds run of 3 realisations at the gold's mean + 2.5 sd: Welch's critical difference
    # at alpha 0.001 (s 0.01 both sides, dof ~2.5) is far wider: no regression; at + 30 sd: one.
    for shift, n in ((2.5, 0), (30.0, 1)):
        run = {"suite": "quick", "realisations": 3, "seeds": [21, 22, 23], "cases": [
            {"name": k, "measured": None if v is None else v,
             "ensemble": {"measured": [None] * 3 if v is None else
                          ([v + shift * s + d for d in (-s, 0, s)] if k == "a" else [v] * 3)}}
            for k, v in vals.items()]}
        expect(f"3 seeds at +{shift} sd", gold.compare(run, g), n)
    # False alarms of an unchanged solver: 33 normal records, gold of 8 draws, runs of 1 draw.
    rng = random.Random(3)
    flagged = runs = caught = 0
    for _ in range(150):
        recs = {f"r{i}": ([rng.gauss(0, 1) for _ in range(8)], 1.0) for i in range(33)}
        g33 = ensemble_gold(recs)
        for _ in range(20):
            runs += 1
            flagged += bool(gold.compare(one_seed({k: rng.gauss(0, 1) for k in recs}), g33))
        caught += bool(gold.compare(one_seed(dict({k: rng.gauss(0, 1) for k in recs},
                                                   r0=rng.gauss(12.0, 1))), g33))
    rate = flagged / runs
    ok = rate <= 0.01
    print(("ok   " if ok else "FAIL ") + f"ensemble false alarms: {flagged} of {runs} unchanged "
          f"runs flagged ({100 * rate:.2f} %, stated {100 * gold.FALSE_ALARM} %)")
    if not ok:
        failures.append("false alarms")
    ok = caught >= 0.8 * 150
    print(("ok   " if ok else "FAIL ") + f"ensemble bias of 12 sd on one record: caught in "
          f"{caught} of 150 golds")
    if not ok:
        failures.append("bias")
    return failures


if __name__ == "__main__":
    sys.exit(main())
