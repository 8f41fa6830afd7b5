#!/usr/bin/env python3
"""The gold record of a suite: every measured value of a blessed run, with its band, or (an
ensemble gold) every record's realisations over several seeds.

    gold.py compare RESULTS_DIR [--gold FILE]         exit 1 when a record drifts off its band
    gold.py bless RESULTS_DIR --reason TEXT [--gold FILE]   write FILE from RESULTS_DIR
    gold.py bless-ensemble SEEDS_DIR --reason TEXT [--gold FILE]   from a `verify --seeds` run

Ensemble gold (schema 2; quick.json). A bed is chaotic: a change of the last bit is another
realisation, and a record moves by its seed scatter. The gold holds each record's values at
n >= 8 seeds (mean m, sample deviation s, the C++ ensemble verdict), and a run is compared
with them as draws of the same population, at a false-alarm rate FALSE_ALARM per compared
run over all N records together (Bonferroni: alpha = FALSE_ALARM / N per record, two-sided):
  one realisation x: a regression where |x - m| > t_{1-alpha/2, n-1} s' sqrt(1 + 1/n) (the
    prediction interval of a new draw);
  k realisations (a --seeds run, mean x, deviation s_x): where |x - m| exceeds Welch's
    critical difference at alpha.
s' = max(s, SD_FLOOR x the record's tolerance scale): a record whose seeds agree (a
deterministic value) is held to a hundredth of its tolerance, not to zero. The same test is
made on each realisation's deviation from its own theory ((m - t)/|t| or m - t), which cancels
what the theory tracks of a realisation (its packed voidage moves a packed line's slope by
10 %), each of the two at alpha/2. Values must stay
null where the gold's are null. Each record also holds what one realisation scores
(one_seed: pass or fail where the prediction interval of its deviation from theory lies
wholly inside or outside the tolerance, "either" where it straddles it: a scatter-limited
record, which the quick suite's test then lets pass or fail). The smallest bias each record detects (half of the time) is
the interval's half-width: `gold.py power GOLD` prints it at one and at five realisations.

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

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import stats  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
BAND_FRACTION = 0.25  # of the record's tolerance
FALSE_ALARM = 0.005  # ensemble gold: chance that a run of an unchanged solver is flagged at all
SD_FLOOR = 0.01  # ensemble gold: the least spread, as a fraction of the tolerance scale
POWER_SEEDS = 5  # ensemble gold: the realisations `power` quotes beside one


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


def write_gold(gold, given):
    """Writes a gold object to `given` or verification/gold/<suite>.json; returns the path."""
    path = gold_path(gold.get("suite"), given)
    tmp = path + ".tmp"  # whole or not at all: written, then renamed over the gold
    with open(tmp, "w", encoding="utf-8") as f:
        json.dump(gold, f, indent=2, sort_keys=True)
        f.write("\n")
    os.replace(tmp, path)
    return path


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
    path = write_gold(gold, args.gold)
    print(f"gold: blessed {len(records)} records of suite {gold['suite']} at commit "
          f"{gold['commit']} into {path}: {args.reason}")
    return 0


def tolerance_scale(record):
    """The record's tolerance in the units of its measured value (relative: tol |theory|;
    absolute: tol; upper-bound: |theory|, the bound); None where it has none."""
    kind, tol, theory = (record.get("error_kind", "relative"), record.get("tolerance"),
                         record.get("theory"))
    if kind in ("relative", "outcome") and _num(tol) and _num(theory) and tol * theory != 0:
        return abs(tol * theory)
    if kind == "absolute" and _num(tol) and tol > 0:
        return tol
    if kind == "upper-bound" and _num(theory) and theory != 0:
        return abs(theory)
    return None


def _values(xs):
    return [x for x in xs if _num(x)]


def deviation(record, measured, theory):
    """A realisation's deviation from its theory in the record's terms (the C++ ensemble's):
    (m - t)/|t| relative, m - t absolute or against an upper bound; None where not numeric."""
    kind = record.get("error_kind", "relative")
    if not (_num(measured) and _num(theory)):
        return None
    if kind == "relative":
        return (measured - theory) / abs(theory) if theory else None
    return measured - theory if kind in ("absolute", "upper-bound") else None


def one_seed_outcome(g, alpha):
    """What one new realisation of the record scores: "pass" or "fail" where the prediction
    interval of its deviation (at alpha) lies wholly inside or outside the acceptance, "either"
    where it straddles a limit (a scatter-limited record: one seed passes or fails by chance);
    identical realisations decide as one; None where the record is not scored on a deviation
    (an outcome, a null value)."""
    devs = g["deviations"]
    if not devs or any(d is None for d in devs) or len(devs) < 2 or g["deviation_mean"] is None:
        return None
    m, sd = g["deviation_mean"], g["deviation_sd"]
    kind, tol = g.get("error_kind"), g.get("tolerance")
    if sd == 0:  # identical realisations (a regime flag, a bracket): decided as one
        if kind == "upper-bound":
            return "pass" if m < 0 else "fail"
        return ("pass" if abs(m) <= tol else "fail") if _num(tol) else None
    h = stats.prediction_half_width(max(sd, g["deviation_floor"]), len(devs), alpha)
    lo, hi = m - h, m + h
    if kind == "upper-bound":
        return "pass" if hi < 0 else ("fail" if lo >= 0 else "either")
    if not _num(tol):
        return None
    if -tol <= lo and hi <= tol:
        return "pass"
    if hi < -tol or lo > tol:
        return "fail"
    return "either"


def bless_ensemble(args):
    res = load_results(args.dir)
    if res.get("realisations", 1) < 2 or "seeds" not in res:
        print(f"gold: {args.dir}/results.json is not a --seeds run (realisations "
              f"{res.get('realisations', 1)}); bless-ensemble needs one with 8 or more")
        return 2
    records = {}
    for r in res.get("cases", []):
        e = r.get("ensemble", {})
        vals = e.get("measured", [])
        num = _values(vals)
        scale = tolerance_scale(r)
        m, sd = stats.mean_sd(num) if num else (None, None)
        floor = SD_FLOOR * scale if scale else (1e-9 * max(1.0, abs(m)) if num else None)
        devs = [deviation(r, x, t) for x, t in zip(vals, e.get("theory", []))]
        dnum = [d for d in devs if d is not None]
        d_mean, d_sd = stats.mean_sd(dnum) if len(dnum) == len(vals) and dnum else (None, None)
        tol = r.get("tolerance")
        d_floor = (SD_FLOOR * tol if r.get("error_kind") != "upper-bound" and _num(tol) and tol > 0
                   else 1e-9 * max(1.0, abs(d_mean or 0.0)))
        records[r["name"]] = {
            "deviation_mean": d_mean, "deviation_sd": d_sd,
            "deviation_floor": d_floor if d_mean is not None else None,
            "n": len(vals), "seeds": e.get("seeds"), "values": vals, "mean": m, "sd": sd,
            "deviations": devs, "one_seed": None,
            "sd_floor": floor, "tolerance_scale": scale, "error_kind": r.get("error_kind"),
            "theory": r.get("theory"), "tolerance": r.get("tolerance"),
            "verdict": r.get("verdict"), "n_to_decide": e.get("n_to_decide"),
            "measured_everywhere": len(num) == len(vals), "measured_nowhere": not num}
    alpha = FALSE_ALARM / max(1, sum(1 for g in records.values() if not g["measured_nowhere"]))
    for name, g in records.items():
        g["one_seed"] = one_seed_outcome(g, alpha)
    gold = {"schema_version": 2, "kind": "ensemble", "suite": res.get("suite"),
            "commit": res.get("commit"), "blessed": datetime.date.today().isoformat(),
            "reason": args.reason, "seeds": res.get("seeds"), "false_alarm": FALSE_ALARM,
            "sd_floor_fraction": SD_FLOOR,
            "rule": __doc__.split("Ensemble gold (schema 2; quick.json). ")[1].split("\n\n")[0]
            .replace("\n", " "), "records": records}
    path = write_gold(gold, args.gold)
    print(f"gold: blessed the ensembles of {len(records)} records of suite {gold['suite']} over "
          f"seeds {gold['seeds']} at commit {gold['commit']} into {path}: {args.reason}")
    return 0


def _alpha(gold):
    numeric = sum(1 for g in gold["records"].values() if not g.get("measured_nowhere"))
    return gold.get("false_alarm", FALSE_ALARM) / max(1, numeric)


def _sd_used(g):
    return max(g["sd"] or 0.0, g["sd_floor"] or 0.0)


def ensemble_critical(g, alpha, k=1, sd_new=None, of="measured"):
    """The largest |mean of k new realisations - gold mean| that is not a regression, of the
    measured values or (of="deviation") of their deviations from theory."""
    sd, floor = ((g["sd"], g["sd_floor"]) if of == "measured"
                 else (g["deviation_sd"], g["deviation_floor"]))
    s = max(sd or 0.0, floor or 0.0)
    if k <= 1:
        return stats.prediction_half_width(s, g["n"], alpha)
    return stats.mean_test_half_width(s, g["n"], max(sd_new or 0.0, floor or 0.0), k, alpha)


def _tests(g):
    """The comparisons a gold record takes: its measured values and, where the gold holds
    them at every seed, their deviations from theory (which cancel what the theory tracks of a
    realisation, such as its packed voidage); each at half the record's false-alarm rate."""
    return ["measured"] + (["deviation"] if g.get("deviation_mean") is not None else [])


def compare_ensemble(results, gold, subset=False):
    """Problems of a results object (one realisation, or a --seeds ensemble) against an
    ensemble gold (the module's rule)."""
    problems = []
    now = {r["name"]: r for r in results.get("cases", [])}
    for name in sorted(set(gold["records"]) - set(now)):
        if not subset:
            problems.append(f"{name}: in the gold record, absent now")
    for name in sorted(set(now) - set(gold["records"])):
        problems.append(f"{name}: new, not in the gold record (re-bless to add it)")
    alpha = _alpha(gold)
    k_run = results.get("realisations", 1)
    for name, g in gold["records"].items():
        r = now.get(name)
        if r is None:
            continue
        vals = r.get("ensemble", {}).get("measured") if k_run > 1 else [r.get("measured")]
        num = _values(vals or [])
        if g.get("measured_nowhere"):
            if num:
                problems.append(f"{name}: measured {num}, null at every gold seed")
            continue
        if len(num) < len(vals or [None]):
            if g.get("measured_everywhere"):
                problems.append(f"{name}: not measured now ({vals}), measured at every gold seed")
            continue
        theories = r.get("ensemble", {}).get("theory") if k_run > 1 else [r.get("theory")]
        tests = _tests(g)
        a = alpha / len(tests)
        for of in tests:
            if of == "measured":
                xs, ref, sd_ref = num, g["mean"], g["sd"]
            else:
                xs = [deviation(g, x, t) for x, t in zip(vals, theories or [])]
                if len(xs) != len(num) or any(x is None for x in xs):
                    problems.append(f"{name}: no deviation from theory now, one at every gold seed")
                    continue
                ref, sd_ref = g["deviation_mean"], g["deviation_sd"]
            m_now, sd_now = stats.mean_sd(xs)
            crit = ensemble_critical(g, a, len(xs), sd_now, of)
            if abs(m_now - ref) > crit:
                what = ("" if of == "measured" else "deviation from theory, ") + (
                    "measured" if len(xs) == 1 else f"mean of {len(xs)} realisations")
                problems.append(
                    f"{name}: {what} {m_now:.6g} is off the gold ensemble {ref:.6g} (n "
                    f"{g['n']}, sd {sd_ref:.3g}) by {abs(m_now - ref):.3g}, beyond {crit:.3g} "
                    f"(false-alarm rate {a:.2g} per test)")
    return problems


def seeds_note(results, gold):
    """A line where the run's realisations overlap the gold's seeds or differ from them."""
    gs = set(gold.get("seeds") or [])
    rs = results.get("seeds") or ([results["seed"]] if results.get("seed") is not None else [])
    if not rs:  # a one-realisation run with --set particles.seed=N: its runs' overrides say
        found = {o.split("=", 1)[1] for run in (results.get("runs") or {}).values()
                 for o in run.get("overrides", []) if o.startswith("particles.seed=")}
        rs = [int(x) for x in found if x.isdigit()] if len(found) == 1 else []
    if not rs:
        return "the run's seed is not recorded (the scenes' own, seed 1 unless --set)"
    same = sorted(set(rs) & gs)
    if same:
        return (f"the run's seeds {sorted(rs)} include gold seeds {same}: an unchanged solver "
                f"repeats those values, so they are no independent draw")
    return f"the run's seeds {sorted(rs)} are not among the gold's {sorted(gs)}: independent draws"


def power(args):
    with open(args.gold, encoding="utf-8") as f:
        gold = json.load(f)
    alpha = _alpha(gold)
    print(f"{args.gold}: {len(gold['records'])} records, seeds {gold.get('seeds')}, "
          f"false-alarm rate {gold.get('false_alarm')} per run ({alpha:.2g} per record)")
    print("bias@k: the shift of the measured value that k realisations detect half of the time"
          " (and over the tolerance scale); dev@k: the same of the deviation from theory, in"
          " tolerances")
    print(f"{'record':52s} {'n':>3s} {'sd':>10s} {'sd/tol':>7s} {'bias@1':>9s} "
          f"{'/tol':>6s} {'bias@' + str(POWER_SEEDS):>9s} {'/tol':>6s} {'dev@1':>6s} "
          f"{'dev@' + str(POWER_SEEDS):>6s} verdict")
    for name, g in sorted(gold["records"].items()):
        if g.get("measured_nowhere") or not g.get("measured_everywhere"):
            print(f"{name:52s} {g['n']:3d}  (not measured at every seed: compared as null or skipped)")
            continue
        a = alpha / len(_tests(g))
        b1 = ensemble_critical(g, a, 1)
        bk = ensemble_critical(g, a, POWER_SEEDS, g["sd"])
        sc = g.get("tolerance_scale")
        rel = (lambda x: f"{x / sc:6.2f}") if sc else (lambda x: "     -")
        line = (f"{name:52s} {g['n']:3d} {g['sd']:10.3g} {rel(g['sd'])} {b1:9.3g} {rel(b1)} "
                f"{bk:9.3g} {rel(bk)}")
        if "deviation" in _tests(g):
            tol = g.get("tolerance") or 0.0
            d1 = ensemble_critical(g, a, 1, of="deviation")
            dk = ensemble_critical(g, a, POWER_SEEDS, g["deviation_sd"], of="deviation")
            drel = (lambda x: f"{x / tol:6.2f}") if tol else (lambda x: "     -")
            line += f" {drel(d1)} {drel(dk)}"
        else:
            line += "      -      -"
        print(line + f" {g.get('verdict')}")
    return 0


def compare(results, gold, subset=False):
    """Problems (text) of a results object against a gold object. subset: the results hold
    some of the suite's cases only (a reduced run); gold records absent from them are skipped."""
    if gold.get("schema_version") == 2:
        return compare_ensemble(results, gold, subset)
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
    if gold.get("schema_version") == 2:
        print("gold: " + seeds_note(res, gold))
    print(f"gold ({path}, blessed {gold.get('blessed')} at {gold.get('commit')}: "
          f"{gold.get('reason')}): {len(gold['records'])} records, {len(problems)} off "
          + ("the gold ensemble" if gold.get("schema_version") == 2 else "their band"))
    if problems and gold.get("schema_version") == 2:
        print("If the change is intended: run the suite at the gold's seeds (fluidbed verify "
              f"--seeds {','.join(str(x) for x in gold.get('seeds') or [])} --out DIR) and /usr/bin/python3 "
              "verification/gold/gold.py bless-ensemble DIR --reason '...'")
    elif problems:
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
    e = sub.add_parser("bless-ensemble")
    e.add_argument("dir")
    e.add_argument("--reason", required=True)
    e.add_argument("--gold")
    pw = sub.add_parser("power")
    pw.add_argument("gold")
    args = ap.parse_args(argv)
    return {"compare": compare_cmd, "bless": bless, "bless-ensemble": bless_ensemble,
            "power": power}[args.cmd](args)


if __name__ == "__main__":
    sys.exit(main())
