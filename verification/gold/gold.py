#!/usr/bin/env python3
"""The gold record of a suite: every measured value of a blessed run, with its band.

    gold.py compare RESULTS_DIR [--gold FILE]         exit 1 when a record drifts off its band
    gold.py bless RESULTS_DIR --reason TEXT [--gold FILE]   write FILE from RESULTS_DIR

FILE defaults to verification/gold/<suite>.json. A drift fails even where pass/fail does not
change: each record's measured value must lie within its band of the gold value, and a record
that appears or disappears fails too. Bands (band_of): a quarter of the record's tolerance,
in the record's own terms (relative: 0.25 tol |theory|; absolute: 0.25 tol; upper-bound:
0.25 |gold measured|; outcome: the outcome and the check's measured value within 0.25 tol
|theory|; a scatter-limited record, expected "scatter": its expected_range, the realisations
of its seeds, in place of a band); a null value must stay null. The runs are deterministic on one machine kind and
compiler (no -march=native by default), so the band is room for a change that is meant to be
harmless, not for noise. Re-blessing records the reason, the commit and the date.
"""
import argparse
import datetime
import json
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
BAND_FRACTION = 0.25  # of the record's tolerance


def _num(x):
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


def band_of(record):
    """(band, why) around the gold measured value of one record (a scatter-limited record is
    held to its range instead: range_of)."""
    kind, tol, theory, m = (record.get("error_kind", "relative"), record.get("tolerance"),
                            record.get("theory"), record.get("measured"))
    if kind in ("relative", "outcome") and _num(tol) and _num(theory):
        return BAND_FRACTION * tol * abs(theory), f"{BAND_FRACTION} x tolerance x |theory|"
    if kind == "absolute" and _num(tol):
        return BAND_FRACTION * tol, f"{BAND_FRACTION} x tolerance (absolute)"
    if kind == "upper-bound" and _num(m):
        return BAND_FRACTION * abs(m), f"{BAND_FRACTION} x |measured| (one-sided bound)"
    return 0.0, "exact (no tolerance to scale)"


def range_of(record):
    """[low, high] of a scatter-limited record (expected "scatter"), else None."""
    lo_hi = record.get("expected_range")
    if record.get("expected") != "scatter" or not isinstance(lo_hi, list) or len(lo_hi) != 2:
        return None
    return [float(lo_hi[0]), float(lo_hi[1])]


def load_results(directory):
    with open(os.path.join(directory, "results.json"), encoding="utf-8") as f:
        return json.load(f)


def gold_path(suite, given):
    return given or os.path.join(HERE, f"{suite}.json")


def bless(args):
    res = load_results(args.dir)
    records = {}
    for r in res.get("cases", []):
        band, why = band_of(r)
        entry = {"measured": r.get("measured") if _num(r.get("measured")) else None,
                 "band": band, "band_reason": why, "pass": r.get("pass")}
        if r.get("error_kind") == "outcome":
            entry["outcome"] = (r.get("details") or {}).get("outcome")
        if range_of(r) is not None:
            entry["range"] = range_of(r)
            entry["band_reason"] = "its expected_range (scatter-limited: the seeds' realisations)"
        records[r["name"]] = entry
    gold = {"schema_version": 1, "suite": res.get("suite"), "commit": res.get("commit"),
            "blessed": datetime.date.today().isoformat(), "reason": args.reason,
            "band_rule": __doc__.split("Bands (band_of): ")[1].split(" Re-blessing")[0]
            .replace("\n", " "), "records": records}
    path = gold_path(res.get("suite"), args.gold)
    with open(path, "w", encoding="utf-8") as f:
        json.dump(gold, f, indent=2, sort_keys=True)
        f.write("\n")
    print(f"gold: blessed {len(records)} records of suite {gold['suite']} at commit "
          f"{gold['commit']} into {path}: {args.reason}")
    return 0


def compare(results, gold, subset=False):
    """Problems (text) of a results object against a gold object. subset: the results hold
    some of the suite's cases only (a reduced run); gold records absent from them are skipped."""
    problems = []
    now = {r["name"]: r for r in results.get("cases", [])}
    for name in sorted(set(gold["records"]) - set(now)):
        if not subset:
            problems.append(f"{name}: in the gold record, absent now")
    for name in sorted(set(now) - set(gold["records"])):
        problems.append(f"{name}: new, not in the gold record (re-bless to add it)")
    for name, g in gold["records"].items():
        r = now.get(name)
        if r is None:
            continue
        m = r.get("measured") if _num(r.get("measured")) else None
        if "outcome" in g and (r.get("details") or {}).get("outcome") != g["outcome"]:
            problems.append(f"{name}: outcome {(r.get('details') or {}).get('outcome')}, gold "
                            f"{g['outcome']}")
        if (m is None) != (g["measured"] is None):
            problems.append(f"{name}: measured {m}, gold {g['measured']}")
        elif m is not None and "range" in g:
            if not g["range"][0] <= m <= g["range"][1]:
                problems.append(f"{name}: measured {m!r} is off its scatter range {g['range']} "
                                f"(gold {g['measured']!r})")
        elif m is not None and abs(m - g["measured"]) > g["band"]:
            problems.append(f"{name}: measured {m!r} is off the gold {g['measured']!r} +- "
                            f"{g['band']:.3g} ({g['band_reason']}) by {abs(m - g['measured']):.3g}")
    return problems


def compare_cmd(args):
    res = load_results(args.dir)
    path = gold_path(res.get("suite"), args.gold)
    with open(path, encoding="utf-8") as f:
        gold = json.load(f)
    problems = compare(res, gold, args.subset)
    for p in problems:
        print("GOLD DRIFT:", p)
    print(f"gold ({path}, blessed {gold.get('blessed')} at {gold.get('commit')}: "
          f"{gold.get('reason')}): {len(gold['records'])} records, {len(problems)} off their band")
    if problems:
        print("If the change is intended: /usr/bin/python3 verification/gold/gold.py bless "
              f"{args.dir} --reason '...'")
    return 1 if problems else 0


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    c = sub.add_parser("compare")
    c.add_argument("dir")
    c.add_argument("--gold")
    c.add_argument("--subset", action="store_true",
                   help="the results hold some of the suite's cases (skip the absent ones)")
    b = sub.add_parser("bless")
    b.add_argument("dir")
    b.add_argument("--reason", required=True)
    b.add_argument("--gold")
    args = ap.parse_args(argv)
    return compare_cmd(args) if args.cmd == "compare" else bless(args)


if __name__ == "__main__":
    sys.exit(main())
