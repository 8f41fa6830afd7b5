#!/usr/bin/python3
"""Tests of compare_baseline.py on the hand-made runs in fixtures/ (no timing involved).

Usage: test_compare_baseline.py CASE   (CASE: one of the functions named case_*; 'all' runs all)
fixtures/baseline is the reference run; the others differ from it in one way each:
  identical      a copy
  slower15       BM_dem_only/water-glass 15 % slower (ns_per_particle_step and real_time)
  slower9        the same benchmark 9 % slower
  faster         BM_coupled/water-glass 20 % faster
  units_missing  BM_plain/no-counter (real_time only) in us instead of ms, same time; one
                 benchmark removed, one added
  other_machine  a copy with another machine.json
  malformed      bm_coupled.json cut off mid-object
"""
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(os.path.dirname(HERE), "compare_baseline.py")
FIX = os.path.join(HERE, "fixtures")
SLOWED = "BM_dem_only/water-glass/real_time"


def run(current, *extra, baseline="baseline"):
    """(exit status, stdout, stderr, --json document) of one comparison."""
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "bench", "compare.json")
        p = subprocess.run([sys.executable, SCRIPT, os.path.join(FIX, baseline),
                            os.path.join(FIX, current), "--json", out, *extra],
                           capture_output=True, text=True)
        doc = json.load(open(out)) if os.path.exists(out) else None
    return p.returncode, p.stdout, p.stderr, doc


def check(cond, what, *context):
    if not cond:
        print(f"FAIL: {what}")
        for c in context:
            print(c)
        sys.exit(1)


def rows_by_name(doc):
    return {r["name"]: r for r in doc["rows"]}


def case_identical():
    rc, out, err, doc = run("identical")
    check(rc == 0, f"identical runs: exit {rc}, expected 0", out, err)
    check(doc["regressions"] == [], "identical runs: regressions listed", doc)
    check(len(doc["rows"]) == 5, "identical runs: 5 rows expected", doc)
    check(all(r["change"] == 0 and r["status"] == "ok" for r in doc["rows"]),
          "identical runs: every change 0 and status ok", doc)
    check(doc["machine"]["same"] is True and "warning" not in doc["machine"],
          "identical runs: same machine, no warning", doc)
    check("WARNING" not in err, "identical runs: no warning printed", err)


def case_slower15():
    rc, out, err, doc = run("slower15")
    check(rc == 1, f"15 % slower: exit {rc}, expected 1", out, err)
    flagged = [r["name"] for r in rows_by_name(doc).values() if r["status"] == "REGRESSION"]
    check(flagged == [SLOWED], f"15 % slower: flagged {flagged}, expected [{SLOWED}]", out)
    r = rows_by_name(doc)[SLOWED]
    check(r["metric"] == "ns_per_particle_step", "15 % slower: metric ns_per_particle_step", r)
    check(abs(r["change"] - 0.15) < 1e-9, f"15 % slower: change {r['change']}", r)
    line = next((l for l in out.splitlines() if l.startswith(SLOWED)), "")
    check("REGRESSION" in line and "+15.0%" in line, "15 % slower: table line", out)


def case_slower9():
    rc, out, err, doc = run("slower9")
    check(rc == 0, f"9 % slower: exit {rc}, expected 0", out, err)
    r = rows_by_name(doc)[SLOWED]
    check(r["status"] == "ok" and abs(r["change"] - 0.09) < 1e-9,
          "9 % slower: not flagged, change 0.09", r)
    check(doc["regressions"] == [], "9 % slower: no regressions", doc)
    # the same run is a regression against a threshold of 5 %
    rc, out, err, doc = run("slower9", "--threshold", "0.05")
    check(rc == 1 and [r["name"] for r in doc["regressions"]] == [SLOWED],
          "9 % slower, --threshold 0.05: flagged", out, err)
    check(doc["threshold"] == 0.05, "threshold recorded", doc)


def case_faster():
    rc, out, err, doc = run("faster")
    check(rc == 0, f"faster: exit {rc}, expected 0", out, err)
    r = rows_by_name(doc)["BM_coupled/water-glass/real_time"]
    check(r["change"] < 0 and abs(r["change"] + 0.2) < 1e-9, "faster: change -0.2", r)
    check(r["status"] != "REGRESSION" and doc["regressions"] == [], "faster: not flagged", doc)


def case_units_missing():
    rc, out, err, doc = run("units_missing")
    check(rc == 0, f"units/missing: exit {rc}, expected 0", out, err)
    r = rows_by_name(doc)["BM_plain/no-counter"]
    check(r["metric"] == "real_time_ns" and r["baseline"] == 2e6 and r["current"] == 2e6
          and r["change"] == 0, "real_time normalised to ns (2 ms = 2000 us)", r)
    check(doc["missing_in_current"] == ["BM_dem_step/water-glass/threads:2/min_time:2.000/real_time"],
          "missing in current", doc)
    check(doc["missing_in_baseline"] == ["BM_dem_step/alumina-air/threads:1/min_time:2.000/real_time"],
          "missing in baseline", doc)
    check("missing in current" in out and "missing in baseline" in out, "missing listed", out)


def case_other_machine():
    rc, out, err, doc = run("other_machine")
    check(rc == 0, f"other machine: exit {rc}, expected 0 (a warning, not a failure)", out, err)
    check(doc["machine"]["same"] is False and "cpu_model" in doc["machine"]["warning"]
          and "nproc" in doc["machine"]["warning"], "other machine: recorded in the JSON", doc)
    check("WARNING" in err and "different machines" in err, "other machine: warning printed", err)


def case_bad_input():
    for current, named in (("malformed", os.path.join(FIX, "malformed", "bm_coupled.json")),
                           ("no_such_run", os.path.join(FIX, "no_such_run"))):
        rc, out, err, doc = run(current)
        check(rc == 2, f"{current}: exit {rc}, expected 2", out, err)
        check(named in err, f"{current}: the message names {named}", err)
        check(doc is None, f"{current}: no JSON written", doc)
    rc, out, err, doc = run("identical", baseline="malformed")
    check(rc == 2 and "malformed/bm_coupled.json" in err, "malformed baseline: exit 2, named", err)


def case_json_regressions():
    rc, out, err, doc = run("slower15")
    check(set(doc) >= {"baseline", "current", "threshold", "rows", "regressions"},
          "--json: top-level keys", doc)
    check(doc["baseline"].endswith("baseline") and doc["current"].endswith("slower15"),
          "--json: folders", doc)
    check(len(doc["regressions"]) == 1, "--json: one regression", doc)
    reg = doc["regressions"][0]
    check(set(reg) == {"name", "metric", "baseline", "current", "change", "status", "noise",
                       "beyond_noise"},
          "--json: row keys", reg)
    check(reg["name"] == SLOWED and reg["status"] == "REGRESSION" and reg == rows_by_name(doc)[SLOWED],
          "--json: the regression is the row of the slowed benchmark", reg)



def case_scatter():
    """The scatter column: the relative stdev of each benchmark's repetitions, combined in
    quadrature for the two runs, computed here independently from the stored baseline (5
    repetitions per benchmark, bm_machine's included) compared with itself (reference: the
    definition in compare_baseline.py, NOISE_FACTOR 2)."""
    import math
    import statistics
    base = os.path.join(os.path.dirname(HERE), "baseline")
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "compare.json")
        p = subprocess.run([sys.executable, SCRIPT, base, base, "--json", out],
                           capture_output=True, text=True)
        check(p.returncode == 0, f"baseline vs itself: exit {p.returncode}", p.stdout, p.stderr)
        doc = json.load(open(out))
    # every bm_*.json of the baseline; the metric: ns_per_particle_step where a benchmark has
    # it, else real_time (a relative scatter, so its unit does not matter)
    samples = {}
    for f in sorted(os.listdir(base)):
        if not (f.startswith("bm_") and f.endswith(".json")):
            continue
        for b in json.load(open(os.path.join(base, f)))["benchmarks"]:
            if b.get("run_type", "iteration") != "iteration":
                continue
            metric = "ns_per_particle_step" if "ns_per_particle_step" in b else "real_time"
            samples.setdefault(b["name"], []).append(float(b[metric]))
    rows = rows_by_name(doc)
    check(set(rows) == set(samples), "scatter: every benchmark compared", sorted(rows))
    for name, v in samples.items():
        rel = statistics.stdev(v) / statistics.median(v) if len(v) >= 2 else 0.0
        expect = math.sqrt(2) * rel
        check(abs(rows[name]["noise"] - expect) <= 1e-12 * max(1.0, expect),
              f"scatter of {name}: {rows[name]['noise']} vs {expect}")
        check(rows[name]["beyond_noise"] is False, f"{name}: a run is not beyond its own scatter")


if __name__ == "__main__":
    cases = {k[5:]: v for k, v in globals().items() if k.startswith("case_")}
    which = sys.argv[1] if len(sys.argv) > 1 else "all"
    if which != "all" and which not in cases:
        print(f"unknown case '{which}'; allowed: all, {', '.join(cases)}")
        sys.exit(2)
    for name, fn in cases.items():
        if which in ("all", name):
            fn()
            print(f"ok: {name}")
