#!/usr/bin/python3
"""Compares a benchmark run against a stored baseline, benchmark by benchmark.

Usage: compare_baseline.py BASELINE_DIR CURRENT_DIR [--threshold 0.10] [--json OUT]

Each folder holds the Google Benchmark JSON files of one run (ci/bench.sh writes bm_*.json) and,
optionally, its machine.json. Benchmarks are matched by name. The metric is the counter
ns_per_particle_step where both sides have it, else real_time converted to ns. A benchmark whose
cost rose by more than the threshold (relative, default 0.10) is a REGRESSION.

Exit status: 0 no regression, 1 at least one regression, 2 bad input (the message names the
file). Benchmarks found on one side only are listed, not failed. The threshold is meaningful only
between runs on one machine: when the two machine.json differ in CPU model or nproc, a warning is
printed and recorded in the JSON ("machine": {"same": false, ...}); it does not fail.
"""
import argparse
import json
import math
import os
import statistics
import sys

NON_BENCHMARK_FILES = {"machine.json", "peer.json", "compare.json"}
TO_NS = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}
COUNTER = "ns_per_particle_step"
# A change smaller than twice the combined relative scatter of the two runs' repetitions is
# marked "within 2x scatter": still flagged above the threshold, but likely noise.
NOISE_FACTOR = 2.0
EPS = 1e-9  # "more than the threshold": a change equal to it, up to rounding, is not flagged


class BadInput(Exception):
    pass


def load_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except OSError as e:
        raise BadInput(f"{path}: cannot read: {e.strerror}")
    except (json.JSONDecodeError, UnicodeDecodeError) as e:
        raise BadInput(f"{path}: not valid JSON: {e}")


def load_run(folder):
    """{name: {"counter": value or None, "real_time_ns": value, "file": file}} of one run."""
    if not os.path.isdir(folder):
        raise BadInput(f"{folder}: no such folder")
    files = sorted(f for f in os.listdir(folder)
                   if f.endswith(".json") and f not in NON_BENCHMARK_FILES)
    if not files:
        raise BadInput(f"{folder}: holds no Google Benchmark JSON file (*.json besides "
                       f"{', '.join(sorted(NON_BENCHMARK_FILES))})")
    samples = {}
    for f in files:
        path = os.path.join(folder, f)
        doc = load_json(path)
        if not isinstance(doc, dict) or not isinstance(doc.get("benchmarks"), list):
            raise BadInput(f"{path}: not a Google Benchmark JSON file (no 'benchmarks' list)")
        for i, b in enumerate(doc["benchmarks"]):
            where = f"{path}: benchmarks[{i}]"
            if not isinstance(b, dict) or not isinstance(b.get("name"), str):
                raise BadInput(f"{where}: no 'name'")
            if b.get("run_type", "iteration") != "iteration" or b.get("error_occurred"):
                continue  # aggregates are recomputed below; errored runs have no timing
            unit = b.get("time_unit", "ns")
            if unit not in TO_NS:
                raise BadInput(f"{where} ({b['name']}): time_unit = '{unit}' unknown; "
                               f"allowed: {', '.join(TO_NS)}")
            try:
                real = float(b["real_time"]) * TO_NS[unit]
                counter = float(b[COUNTER]) if COUNTER in b else None
            except (KeyError, TypeError, ValueError):
                raise BadInput(f"{where} ({b['name']}): real_time or {COUNTER} missing or "
                               f"not a number")
            s = samples.setdefault(b["name"], {"counter": [], "real_time_ns": [], "file": f})
            if s["file"] != f:
                raise BadInput(f"{path}: benchmark {b['name']} also in {s['file']}")
            s["real_time_ns"].append(real)
            if counter is not None:
                s["counter"].append(counter)
    # repetitions: the median of each, and the relative scatter (stdev / median) of each
    def scatter(values):
        return statistics.stdev(values) / statistics.median(values) if len(values) >= 2 else 0.0

    return {name: {"counter": statistics.median(s["counter"]) if s["counter"] else None,
                   "real_time_ns": statistics.median(s["real_time_ns"]), "file": s["file"],
                   "scatter_counter": scatter(s["counter"]) if s["counter"] else 0.0,
                   "scatter_real_time_ns": scatter(s["real_time_ns"])}
            for name, s in samples.items()}


def load_machine(folder):
    path = os.path.join(folder, "machine.json")
    if not os.path.exists(path):
        return None
    m = load_json(path)
    if not isinstance(m, dict):
        raise BadInput(f"{path}: not a JSON object")
    return m


def compare_machines(base, cur):
    keys = ("cpu_model", "nproc")
    out = {"baseline": base, "current": cur}
    if base is None or cur is None:
        out["same"] = None
        out["warning"] = ("machine.json missing in the " +
                          " and ".join(s for s, m in (("baseline", base), ("current", cur)) if m is None) +
                          "; cannot tell whether both runs used one machine")
        return out
    diff = [k for k in keys if base.get(k) != cur.get(k)]
    out["same"] = not diff
    if diff:
        out["warning"] = ("the runs used different machines (" +
                          "; ".join(f"{k}: {base.get(k)!r} vs {cur.get(k)!r}" for k in diff) +
                          "); a relative threshold is meaningful only on one machine")
    return out


def compare(base, cur, threshold):
    rows = []
    for name in sorted(set(base) & set(cur)):
        b, c = base[name], cur[name]
        if b["counter"] is not None and c["counter"] is not None:
            metric, bv, cv = COUNTER, b["counter"], c["counter"]
            sb, sc = b["scatter_counter"], c["scatter_counter"]
        else:
            metric, bv, cv = "real_time_ns", b["real_time_ns"], c["real_time_ns"]
            sb, sc = b["scatter_real_time_ns"], c["scatter_real_time_ns"]
        # Relative scatter of the ratio (first order), from the repetitions of both runs.
        noise = math.sqrt(sb * sb + sc * sc)
        if bv > 0:
            change = cv / bv - 1.0
            status = ("REGRESSION" if change > threshold + EPS else
                      "faster" if change < -threshold - EPS else "ok")
        else:
            change, status = None, "n/a"
        rows.append({"name": name, "metric": metric, "baseline": bv, "current": cv,
                     "change": change, "status": status, "noise": noise,
                     "beyond_noise": change is not None and abs(change) > NOISE_FACTOR * noise})
    return rows


def print_table(rows, threshold):
    w = max([len("benchmark")] + [len(r["name"]) for r in rows])
    print(f"{'benchmark':<{w}}  {'metric':<20}  {'baseline':>12}  {'current':>12}  {'change':>8}"
          f"  {'scatter':>8}  status")
    for r in rows:
        ch = "n/a" if r["change"] is None else f"{100 * r['change']:+.1f}%"
        note = "" if r["beyond_noise"] or r["status"] == "ok" else " (within 2x scatter)"
        print(f"{r['name']:<{w}}  {r['metric']:<20}  {r['baseline']:>12.4g}  {r['current']:>12.4g}"
              f"  {ch:>8}  {100 * r['noise']:>7.1f}%  {r['status']}{note}")
    n = sum(r["status"] == "REGRESSION" for r in rows)
    k = sum(r["status"] == "REGRESSION" and r["beyond_noise"] for r in rows)
    print(f"{n} regression(s) of {len(rows)} benchmark(s) above +{100 * threshold:g} %, {k} of "
          f"them beyond {NOISE_FACTOR:g}x the repetitions' scatter")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("baseline", metavar="BASELINE_DIR")
    ap.add_argument("current", metavar="CURRENT_DIR")
    ap.add_argument("--threshold", type=float, default=0.10,
                    help="relative cost rise flagged as a regression (default 0.10)")
    ap.add_argument("--json", metavar="OUT", help="write the comparison as JSON here")
    a = ap.parse_args(argv)
    if not a.threshold >= 0:
        print(f"compare_baseline.py: --threshold = {a.threshold} must be >= 0", file=sys.stderr)
        return 2
    try:
        base, cur = load_run(a.baseline), load_run(a.current)
        machine = compare_machines(load_machine(a.baseline), load_machine(a.current))
    except BadInput as e:
        print(f"compare_baseline.py: {e}", file=sys.stderr)
        return 2
    rows = compare(base, cur, a.threshold)
    missing_cur = sorted(set(base) - set(cur))
    missing_base = sorted(set(cur) - set(base))
    print(f"baseline {a.baseline}, current {a.current}")
    if "warning" in machine:
        print(f"WARNING: {machine['warning']}", file=sys.stderr)
    print_table(rows, a.threshold)
    for label, names in (("missing in current (in baseline only)", missing_cur),
                         ("missing in baseline (new in current)", missing_base)):
        if names:
            print(f"{label}: {', '.join(names)}")
    regressions = [r for r in rows if r["status"] == "REGRESSION"]
    if a.json:
        doc = {"baseline": a.baseline, "current": a.current, "threshold": a.threshold,
               "rows": rows, "regressions": regressions,
               "missing_in_current": missing_cur, "missing_in_baseline": missing_base,
               "machine": machine}
        try:
            os.makedirs(os.path.dirname(os.path.abspath(a.json)), exist_ok=True)
            with open(a.json, "w") as f:
                json.dump(doc, f, indent=2)
                f.write("\n")
        except OSError as e:
            print(f"compare_baseline.py: {a.json}: cannot write: {e.strerror}", file=sys.stderr)
            return 2
    return 1 if regressions else 0


if __name__ == "__main__":
    sys.exit(main())
