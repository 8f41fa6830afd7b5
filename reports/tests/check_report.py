#!/usr/bin/python3
"""Checks of reports/fluidbed_report.py against the fixture in reports/tests/fixture/.

    /usr/bin/python3 reports/tests/check_report.py --check fixture|missing|bare --work DIR

fixture: the full fixture (real quick-suite results plus synthetic trade/extremes/bench);
missing: a folder without results.json must fail with a non-zero exit and a message;
bare:    results.json alone (no cases, theory or optional parts) must still give every figure;
untrusted: stored verdicts that disagree with their numbers are flagged;
ensemble: a --seeds folder's records judged by their realisations' interval, undecided listed.
Each check copies what it needs into DIR (which it empties first) and never touches the
fixture. This checker imports nothing from the generator: its references are the fixture's
JSON files and the rules stated in reports/README.md.
"""

import argparse
import html.parser
import json
import math
import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
FIXTURE = os.path.join(HERE, "fixture")
GENERATOR = os.path.join(os.path.dirname(HERE), "fluidbed_report.py")
PYTHON = "/usr/bin/python3"  # the interpreter with NumPy and matplotlib (not pyenv's)
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"  # the first 8 bytes of every PNG file (PNG spec, 5.2)

failures = []


def check(condition, message):
    """Record a failed assertion (and go on, so one run lists every failure)."""
    if not condition:
        failures.append(message)
        print(f"FAIL: {message}")


class TableParser(html.parser.HTMLParser):
    """Rows of every <table id=...>, each {attrs, cells: {td class: text}}; and the items of
    every <ol id=...> and <ul id=...>, each its attributes plus "text"."""

    def __init__(self):
        super().__init__()
        self.tables = {}
        self.lists = {}
        self.ids = set()
        self._table = None
        self._row = None
        self._cell = None
        self._list = None
        self._item = None

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if "id" in a:
            self.ids.add(a["id"])
        if tag == "table" and "id" in a:
            self._table = a["id"]
            self.tables[self._table] = []
        elif tag == "tr" and self._table is not None:
            self._row = {"attrs": a, "cells": {}, "order": []}
        elif tag == "td" and self._row is not None:
            self._cell = (a.get("class") or "").split()
            self._text = []
        elif tag in ("ol", "ul") and "id" in a:
            self._list = a["id"]
            self.lists[self._list] = []
        elif tag == "li" and self._list is not None:
            self._item = a
            self._item_text = []
            self.lists[self._list].append(a)

    def handle_endtag(self, tag):
        if tag == "td" and self._cell is not None:
            text = "".join(self._text).strip()
            for cls in self._cell:
                self._row["cells"][cls] = text
            self._row["order"].append(text)
            self._cell = None
        elif tag == "tr" and self._row is not None:
            if self._row["order"]:
                self.tables[self._table].append(self._row)
            self._row = None
        elif tag == "table":
            self._table = None
        elif tag == "li" and self._item is not None:
            self._item["text"] = "".join(self._item_text).strip()
            self._item = None
        elif tag in ("ol", "ul"):
            self._list = None

    def handle_data(self, data):
        if self._cell is not None:
            self._text.append(data)
        if self._item is not None:
            self._item_text.append(data)


def run_generator(directory, out=None):
    cmd = [PYTHON, GENERATOR, directory] + (["--out", out] if out else [])
    return subprocess.run(cmd, capture_output=True, text=True)


def fresh(work, name):
    path = os.path.join(work, name)
    if os.path.exists(path):
        shutil.rmtree(path)
    return path


def assert_png(path):
    # Reference: the brief's "every figure file exists and is a non-empty PNG".
    ok = os.path.isfile(path) and os.path.getsize(path) > len(PNG_SIGNATURE)
    if ok:
        with open(path, "rb") as f:
            ok = f.read(len(PNG_SIGNATURE)) == PNG_SIGNATURE
    check(ok, f"{path} is not a non-empty PNG")


def displayed_measured(record):
    """The measured value as the README's display rule writes it: m/s shown in mm/s, 4
    significant digits, an em dash when null."""
    value = record.get("measured")
    if value is None:
        return "\u2014"
    scale = 1e3 if record.get("unit") == "m/s" else 1.0
    return f"{value * scale:.4g}"


BUDGETS = (0.01, 0.02, 0.05, 0.10)  # README: the 1/2/5/10 % budgets on the estimated error


def independent_points(entries):
    """The runs of one base on the cost-error plane, by the README's rules: only runs with a
    measurement, a wall time and an error take part; the error is error_estimate where it is
    a number, else |error_finest| (older results); the base run (is_base, once per knob under
    one case name) counts once, with the largest of its errors."""
    points = {}
    for e in entries:
        if e.get("outcome") == "refused" or e.get("measured") is None:
            continue
        if not isinstance(e.get("wall_s"), (int, float)):
            continue
        if isinstance(e.get("error_estimate"), (int, float)):
            error = e["error_estimate"]
        elif isinstance(e.get("error_finest"), (int, float)):
            error = abs(e["error_finest"])
        else:
            continue
        key = e["case"] if e.get("is_base") else (e["case"], e["knob"], e["value"])
        if key in points:
            points[key]["error"] = max(points[key]["error"], error)
        else:
            points[key] = {"case": e["case"], "knob": "base" if e.get("is_base") else e["knob"],
                           "wall_s": e["wall_s"], "error": error,
                           "is_base": bool(e.get("is_base"))}
    return list(points.values())


def independent_front(points):
    """Pareto front by a sweep (not the generator's pairwise test): sort by cost, keep a run
    when its error is below every cheaper run's; runs tied in cost and error are all kept."""
    pts = sorted(points, key=lambda p: (p["wall_s"], p["error"]))
    front, best = [], float("inf")
    i = 0
    while i < len(pts):
        j = i
        while j < len(pts) and pts[j]["wall_s"] == pts[i]["wall_s"]:
            j += 1
        group = pts[i:j]  # same cost; sorted by error, so group[0] has the least
        least = group[0]["error"]
        if least < best:
            front += [p for p in group if p["error"] == least]
            best = least
        i = j
    return [(p["case"], p["knob"]) for p in front]


def worst_refinement_change(entries):
    """The largest change between a numeric knob's finest run (error_finest 0) and its nearest
    setting (log scale), computed here independently of report_data (issue 13: advice only
    where the study converges). Settings: value_num, else an AxB grid's cell count."""
    def size(e):
        if isinstance(e.get("value_num"), (int, float)):
            return float(e["value_num"])
        v = str(e.get("value", ""))
        if "x" in v and all(p.isdigit() for p in v.split("x")):
            return float(v.split("x")[0]) * float(v.split("x")[1])
        s, knob = e.get("settings") or {}, e.get("knob")
        if v != "base":
            return None
        if knob == "grid" and s.get("grid"):
            return float(s["grid"][0]) * float(s["grid"][1])
        if knob == "fluid_dim" and s.get("grid"):
            return float(s["grid"][0])
        if knob == "width":
            return s.get("particles")
        x = s.get(knob)
        return float(x) if isinstance(x, (int, float)) and not isinstance(x, bool) else None
    worst = 0.0
    for knob in {e.get("knob") for e in entries}:
        ran = [e for e in entries if e.get("knob") == knob and e.get("measured") is not None
               and isinstance(e.get("error_finest"), (int, float))
               and isinstance(e.get("wall_s"), (int, float)) and e.get("outcome") != "refused"]
        finest = [e for e in ran if e["error_finest"] == 0]
        rest = [e for e in ran if e["error_finest"] != 0 or e is not finest[0]] if finest else []
        rest = [e for e in rest if not finest or e is not finest[0]]
        if not finest or not rest or any(size(e) is None or size(e) <= 0 for e in ran):
            continue
        f = size(finest[0])
        near = min(rest, key=lambda e: abs(math.log(size(e) / f)))
        worst = max(worst, abs(near["error_finest"]))
    return worst


def check_recommendations(base, points, entries, items):
    """Each budget's line names the cheapest run within it (computed here), with its speed-up
    over the base run; or says plainly that no run is within it, with the base's error; or,
    where the study is not converged at the budget (a refinement changes the value by more
    than half of it), gives no advice and says so."""
    base_walls = [e["wall_s"] for e in entries if e.get("is_base")
                  and isinstance(e.get("wall_s"), (int, float)) and e.get("measured") is not None]
    base_point = next((p for p in points if p["is_base"]), None)
    for budget in BUDGETS:
        tag = f"{100 * budget:g}"
        lines = [a for a in items if tag in (a.get("data-budgets") or "").split()]
        check(len(lines) == 1, f"{base}: {len(lines)} recommendation lines for {tag} %")
        if len(lines) != 1:
            continue
        text, named = lines[0].get("text", ""), lines[0].get("data-case")
        worst = worst_refinement_change(entries)
        if worst > 0.5 * budget:
            check(named == "" and "not converged" in text and f"{100 * worst:.2f} %" in text,
                  f"{base} {tag} %: not converged (a refinement changes it by "
                  f"{100 * worst:.2f} %), but the line says {text!r}")
            continue
        within = [p for p in points if p["error"] <= budget]
        if not within:
            check(named == "" and "no run of this study is within" in text.lower()
                  and f"{tag} %" in text,
                  f"{base} {tag} %: no run is within budget, but the line says {text!r}")
            if base_point is not None:
                check(f"{100 * base_point['error']:.2f} %" in text,
                      f"{base} {tag} %: the line does not give the base run's error "
                      f"{100 * base_point['error']:.2f} %: {text!r}")
            continue
        least = min((p["wall_s"], p["error"]) for p in within)
        cheapest = {p["case"] for p in within if (p["wall_s"], p["error"]) == least}
        check(named in cheapest and f" {named} " in f" {text} ",
              f"{base} {tag} %: the line names {named!r} ({text!r}); the cheapest run within "
              f"budget is {sorted(cheapest)}")
        chosen = next((p for p in within if p["case"] == named), None)
        if chosen is not None and not chosen["is_base"] and base_walls:
            ratio = base_walls[0] / chosen["wall_s"]
            speed = f"{ratio:.2f}x faster" if ratio >= 1 else f"{1 / ratio:.2f}x slower"
            check(speed in text, f"{base} {tag} %: no '{speed}' in {text!r}")


def check_fixture(work):
    directory = fresh(work, "fixture-copy")
    shutil.copytree(FIXTURE, directory)
    # The cost table: give the first case an estimate of twice its wall time (ratio 0.5).
    with open(os.path.join(directory, "results.json"), encoding="utf-8") as f:
        copied = json.load(f)
    first_case = copied["cases"][0]["case"]
    for r in copied["cases"]:
        if r["case"] == first_case:
            r["run"]["estimated_wall_s"] = 2.0 * r["run"]["wall_s"]
            r["run"]["estimate_basis"] = "a test basis"
    with open(os.path.join(directory, "results.json"), "w", encoding="utf-8") as f:
        json.dump(copied, f)
    proc = run_generator(directory)
    check(proc.returncode == 0, f"generator exit {proc.returncode}: {proc.stderr[-2000:]}")
    if proc.returncode != 0:
        return
    figures = os.path.join(directory, "report-figures")
    # Reference: the brief, fig1-5 and curves.png always, trade-<base>.png per base of fixture/trade,
    # extremes.png and perf.png because the fixture has extremes/ and bench/.
    with open(os.path.join(FIXTURE, "trade", "results.json"), encoding="utf-8") as f:
        trade = json.load(f)["trade"]
    bases = []
    for e in trade:
        if e["base"] not in bases:
            bases.append(e["base"])
    expected = ([f"fig{i}.png" for i in range(1, 6)] + ["curves.png"]
                + [f"trade-{b}.png" for b in bases]
                + ["extremes.png", "perf.png"])
    for name in expected:
        assert_png(os.path.join(figures, name))

    with open(os.path.join(directory, "report.html"), encoding="utf-8") as f:
        page = f.read()
    # Reference: the brief's section list (report content, items 2-6).
    for heading in ("Scorecard", "Speed-accuracy trade", "Stability at the extremes",
                    "Performance", "Fig. 1", "Fig. 2", "Fig. 3", "Fig. 4", "Fig. 5"):
        check(heading in page, f"report.html lacks '{heading}'")
    # Reference: self-contained, the figures are embedded as data URIs.
    check(page.count("data:image/png;base64,") >= len(expected),
          "report.html does not embed every figure as a data URI")

    parser = TableParser()
    parser.feed(page)
    # Reference: fixture/results.json "cases", in order, one row each.
    with open(os.path.join(FIXTURE, "results.json"), encoding="utf-8") as f:
        records = json.load(f)["cases"]
    rows = parser.tables.get("scorecard", [])
    check(len(rows) == len(records),
          f"scorecard has {len(rows)} rows, results.json {len(records)} records")
    for i, (row, record) in enumerate(zip(rows, records)):
        check(row["attrs"].get("data-name") == record["name"],
              f"scorecard row {i}: name {row['attrs'].get('data-name')} != {record['name']}")
        check(row["cells"].get("case") == record["case"]
              and row["cells"].get("quantity") == record["quantity"],
              f"scorecard row {i}: case/quantity cells differ from {record['name']}")
        check(row["cells"].get("measured") == displayed_measured(record),
              f"scorecard row {i} ({record['name']}): measured "
              f"{row['cells'].get('measured')!r} != {displayed_measured(record)!r}")
        verdict = row["cells"].get("verdict", "")
        want = "pass" if record["pass"] else "fail"
        check(verdict.startswith(want) and row["attrs"].get("data-pass") == str(
            bool(record["pass"])).lower(),
              f"scorecard row {i} ({record['name']}): verdict {verdict!r}, record pass "
              f"{record['pass']}")

    # Reference: one cost row per case that has a folder in cases/, in results.json order,
    # and the sum; the measured wall time as stored; the ratio of the one estimated case 0.5.
    run_cases = []
    for r in records:
        if r["case"] not in run_cases and os.path.isdir(os.path.join(FIXTURE, "cases", r["case"])):
            run_cases.append(r["case"])
    cost = parser.tables.get("cost", [])
    check(len(cost) == len(run_cases) + 1,
          f"cost table has {len(cost)} rows, expected {len(run_cases)} cases and a sum")
    walls = {r["case"]: r["run"]["wall_s"] for r in records}
    for row, case in zip(cost, run_cases):
        check(row["order"][0] == case and row["order"][5] == f"{walls[case]:.4g}",
              f"cost row {row['order'][:6]} != {case}, wall {walls[case]:.4g}")
        want_ratio = "0.5" if case == first_case else "-"
        check(row["order"][8] == want_ratio,
              f"cost row {case}: measured/estimated {row['order'][8]!r}, expected {want_ratio}")
    check("a test basis" in page, "the cost model's basis is not shown")

    # Reference: the brief keeps older results covered: the fixture must hold a base whose
    # entries have no error_estimate (the fallback to |error_finest|) and one with it.
    with_estimate = {e["base"] for e in trade if isinstance(e.get("error_estimate"), (int, float))}
    check(with_estimate and set(bases) - with_estimate,
          f"the fixture needs bases with and without error_estimate; with: {sorted(with_estimate)}")
    # Reference: the Pareto front computed here from fixture/trade/results.json.
    for base in bases:
        entries = [e for e in trade if e["base"] == base]
        items = parser.lists.get(f"pareto-{base}")
        check(items is not None, f"no Pareto list for {base}")
        if items is None:
            continue
        listed = [(a.get("data-case"), a.get("data-knob")) for a in items]
        points = independent_points(entries)
        want = independent_front(points)
        check(listed == want, f"Pareto front of {base}: listed {listed}, expected {want}")
        # Reference: the cheapest run within each budget, computed here from the same points.
        recommend = parser.lists.get(f"recommend-{base}")
        check(recommend is not None, f"no recommendation list for {base}")
        if recommend is not None:
            check_recommendations(base, points, entries, recommend)
        # Reference: the table shows both errors; results without error_estimate (the
        # fixture's older-format group) leave the estimate column empty but still render.
        rows = parser.tables.get(f"trade-table-{base}", [])
        for row, e in zip(rows, entries):
            est = e.get("error_estimate")
            want_est = f"{100 * est:.2f} %" if isinstance(est, (int, float)) else "\u2014"
            check(row["order"][10] == want_est,
                  f"{base} table, {e['case']}: estimated error {row['order'][10]!r} != "
                  f"{want_est!r}")
        if not any(isinstance(e.get("error_estimate"), (int, float)) for e in entries):
            check(f"measure-{base}" in parser.ids,
                  f"{base} has no error_estimate, but the report does not say so")
        # Reference: refused runs are in the table, not on the front.
        refused = [e["case"] for e in entries if e.get("outcome") == "refused"]
        table_cases = [r["order"][0] for r in parser.tables.get(f"trade-table-{base}", [])]
        for case in refused:
            check(case in table_cases, f"refused run {case} is missing from the {base} table")
        check(len(table_cases) == len(entries),
              f"trade table of {base} has {len(table_cases)} rows, fixture {len(entries)}")

    # Reference: fixture/extremes/results.json has an "unstable-undetected" entry.
    with open(os.path.join(FIXTURE, "extremes", "results.json"), encoding="utf-8") as f:
        extremes = json.load(f)["extremes"]
    if any(e["outcome"] == "unstable-undetected" for e in extremes):
        check("unstable-banner" in parser.ids and "a bug" in page.lower(),
              "no 'a bug' banner for the unstable-undetected extremes entry")
    check(len(parser.tables.get("extremes-table", [])) == len(extremes),
          "extremes table rows differ from fixture/extremes/results.json")
    # Reference: fixture/bench/compare.json lists regressions above its threshold.
    with open(os.path.join(FIXTURE, "bench", "compare.json"), encoding="utf-8") as f:
        compare = json.load(f)
    highlighted = [r for r in parser.tables.get("compare-table", [])
                   if "highlight" in (r["attrs"].get("class") or "")]
    check(len(highlighted) == len(compare["regressions"]),
          f"{len(highlighted)} highlighted baseline rows, compare.json has "
          f"{len(compare['regressions'])} regressions")


def check_missing(work):
    # Reference: the brief, "exit non-zero with a clear message if DIR/results.json is missing".
    directory = fresh(work, "no-results")
    os.makedirs(os.path.join(directory, "cases"))
    proc = run_generator(directory)
    check(proc.returncode != 0, "generator succeeded on a folder without results.json")
    check("results.json" in proc.stderr, f"no message naming results.json: {proc.stderr!r}")
    check(not os.path.exists(os.path.join(directory, "report.html")),
          "report.html written for a folder without results.json")


def check_bare(work):
    # Reference: the brief, "never crash on a missing optional part"; figures always written.
    directory = fresh(work, "bare")
    os.makedirs(directory)
    shutil.copy(os.path.join(FIXTURE, "results.json"), directory)
    out = os.path.join(work, "bare-out")
    proc = run_generator(directory, out)
    check(proc.returncode == 0, f"generator exit {proc.returncode}: {proc.stderr[-2000:]}")
    for name in [f"fig{i}.png" for i in range(1, 6)] + ["curves.png"]:
        assert_png(os.path.join(out, "report-figures", name))
    path = os.path.join(out, "report.html")
    page = open(path, encoding="utf-8").read() if os.path.isfile(path) else ""
    # Reference: the brief, a section with no data says "no data in this results folder".
    for section in ("Speed-accuracy trade", "Stability at the extremes", "Performance"):
        start = page.find(section)
        check(start >= 0 and "no data in this results folder" in page[start:start + 2000],
              f"section '{section}' does not say it has no data")


def check_untrusted(work):
    # Reference: issue 13, "the report recomputes each verdict from measured, theory and
    # tolerance and flags a disagreement; NaN never passes; never a traceback". Each record
    # below is built so that its recomputed verdict is known exactly.
    directory = fresh(work, "untrusted")
    os.makedirs(directory)
    base = {"case": "c", "scenario": "s", "unit": "-", "paper": None, "error": 0.0,
            "error_kind": "relative", "tolerance": 0.1, "tolerance_reason": "test",
            "expected": "pass"}
    records = [
        dict(base, name="c/nan", quantity="nan", measured=None, theory=1.0, **{"pass": True}),
        dict(base, name="c/beyond", quantity="beyond", measured=2.0, theory=1.0, **{"pass": True}),
        dict(base, name="c/good", quantity="good", measured=1.05, theory=1.0, **{"pass": True}),
        dict(base, name="c/bound", quantity="bound", measured=-3.0, theory=0.0, tolerance=0.0,
             error_kind="upper-bound", **{"pass": True}),
        # a bounded expected failure: within its range expected, off it a regression
        dict(base, name="c/xfail", quantity="xfail", measured=3.0, theory=1.0, expected="fail",
             expected_range=[2.5, 3.5], **{"pass": False}),
        dict(base, name="c/xfail-off", quantity="xfail-off", measured=5.0, theory=1.0,
             expected="fail", expected_range=[2.5, 3.5], **{"pass": False}),
        # scatter-limited (expected "scatter"): a fail within its range is expected, one off
        # its range is a regression, a pass within it a pass
        dict(base, name="c/sc-in", quantity="sc-in", measured=1.2, theory=1.0, expected="scatter",
             expected_range=[0.9, 1.3], **{"pass": False}),
        dict(base, name="c/sc-off", quantity="sc-off", measured=1.4, theory=1.0,
             expected="scatter", expected_range=[0.9, 1.3], **{"pass": False}),
        dict(base, name="c/sc-pass", quantity="sc-pass", measured=1.05, theory=1.0,
             expected="scatter", expected_range=[0.9, 1.3], **{"pass": True}),
        # informational (a bubbling bed's voidage against the uniform eps_eq): never counted
        dict(base, name="c/info", quantity="info", measured=1.5, theory=1.0, expected="info",
             **{"pass": False}),
    ]
    with open(os.path.join(directory, "results.json"), "w", encoding="utf-8") as f:
        json.dump({"schema_version": 1, "suite": "quick", "passed": 5, "records": 10,
                   "unexpected_outcomes": 0, "cases": records, "runs": {}}, f)
    proc = run_generator(directory)
    check(proc.returncode == 0, f"generator exit {proc.returncode}: {proc.stderr[-2000:]}")
    page = open(os.path.join(directory, "report.html"), encoding="utf-8").read()
    parser = TableParser()
    parser.feed(page)
    verdicts = {r["attrs"].get("data-name"): r["cells"].get("verdict", "")
                for r in parser.tables.get("scorecard", [])}
    for name, want in (("c/nan", "fail (the stored verdict True disagrees"),
                       ("c/beyond", "fail (the stored verdict True disagrees"),
                       ("c/good", "pass"), ("c/bound", "pass"), ("c/xfail", "fail (expected, within"),
                       ("c/xfail-off", "fail (regression: off its expected-fail range"),
                       ("c/sc-in", "fail (scatter-limited: within"),
                       ("c/sc-off", "fail (regression: off its scatter range"),
                       ("c/sc-pass", "pass (scatter-limited, within"),
                       ("c/info", "fail (informational: not scored)")):
        check(verdicts.get(name, "").startswith(want),
              f"{name}: verdict {verdicts.get(name)!r}, expected to start {want!r}")
    check("10 records: 3 pass as expected, 2 expected failures, 4 failures (regressions)" in page
          and "1 informational (not scored)" in page and "2 stored verdict(s) disagree" in page,
          "the header does not count the recomputed verdicts (3 pass, 2 expected failures, "
          "4 failures, 2 disagreements)")
    # Files that are not results: a binary file, a wrong type, a newer schema. Exit 2 with a
    # message naming the problem, never a traceback.
    for label, content, needle in (
            ("binary", b"\x89PNG\r\n\x1a\n\x00\xff\xfe", "is not valid JSON"),
            ("cases-type", b'{"cases": "x"}', "'cases' must be a list"),
            ("pass-type", json.dumps({"cases": [dict(records[2], **{"pass": "no"})]}).encode(),
             "cases[0].pass = 'no' must be bool"),
            ("schema", b'{"schema_version": 99, "cases": []}', "schema_version = 99")):
        bad = fresh(work, f"bad-{label}")
        os.makedirs(bad)
        with open(os.path.join(bad, "results.json"), "wb") as f:
            f.write(content)
        proc = run_generator(bad)
        check(proc.returncode == 2 and needle in proc.stderr and "Traceback" not in proc.stderr,
              f"{label}: exit {proc.returncode}, stderr {proc.stderr[-500:]!r}")


def check_ensemble(work):
    # Reference: issue 39, "the report draws each record's realisations and the mean's interval
    # and lists undecided records"; the verdicts are the interval rule of reports/README.md,
    # computed here by hand: three realisations, t_0.975(2 dof) = 4.303, half-width
    # 4.303 sd / sqrt(3). measured [1.01, 1.02, 1.03] on theory 1: d = 0.02 +- 0.0248, inside
    # 0.1 (pass); [1.05, 1.10, 1.15]: d = 0.10 on the limit (undecided); [1.5, 1.6, 1.55]:
    # 0.55 +- 0.12, outside (fail).
    directory = fresh(work, "ensemble")
    base = {"case": "c", "scenario": "s", "unit": "-", "paper": None, "error_kind": "relative",
            "tolerance": 0.1, "tolerance_reason": "test", "expected": "pass"}
    seeds = [1, 2, 3]
    specs = [("c/pass", [1.01, 1.02, 1.03], "pass", {}),
             ("c/undecided", [1.05, 1.10, 1.15], "undecided", {}),
             ("c/fail", [1.5, 1.6, 1.55], "fail", {}),
             ("c/disagree", [1.01, 1.02, 1.03], "fail", {}),
             ("c/xfail", [1.5, 1.6, 1.55], "fail", {"expected": "fail",
                                                     "expected_range": [1.4, 1.7]})]
    records = []
    for name, ms, verdict, extra in specs:
        records.append(dict(base, name=name, quantity=name[2:], measured=sum(ms) / 3, theory=1.0,
                            error=abs(sum(ms) / 3 - 1), verdict=verdict,
                            ensemble={"n": 3, "seeds": seeds, "measured": ms,
                                      "theory": [1.0] * 3, "passes": [abs(m - 1) <= 0.1 for m in ms],
                                      "n_to_decide": -1 if verdict == "undecided" else 0},
                            **{"pass": verdict == "pass"}, **extra))
    for s in seeds:
        os.makedirs(os.path.join(directory, f"seed-{s}"))
        k = seeds.index(s)
        one = [dict(base, name=r["name"], quantity=r["quantity"], measured=r["ensemble"]["measured"][k],
                    theory=1.0, details={"note": f"seed {s}"}, **{"pass": r["ensemble"]["passes"][k]})
               for r in records]
        with open(os.path.join(directory, f"seed-{s}", "results.json"), "w", encoding="utf-8") as f:
            json.dump({"schema_version": 1, "suite": "quick", "realisations": 1, "seed": s,
                       "cases": one, "runs": {}}, f)
    with open(os.path.join(directory, "results.json"), "w", encoding="utf-8") as f:
        json.dump({"schema_version": 1, "suite": "quick", "realisations": 3, "seeds": seeds,
                   "cases": records}, f)
    proc = run_generator(directory)
    check(proc.returncode == 0, f"generator exit {proc.returncode}: {proc.stderr[-2000:]}")
    page = open(os.path.join(directory, "report.html"), encoding="utf-8").read()
    parser = TableParser()
    parser.feed(page)
    rows = {r["attrs"].get("data-name"): r["cells"] for r in parser.tables.get("scorecard", [])}
    for name, want in (("c/pass", "pass over 3 realisations"),
                       ("c/undecided", "undecided over 3 realisations: needs more"),
                       ("c/fail", "fail over 3 realisations (regression)"),
                       ("c/disagree", "pass over 3 realisations (the stored verdict 'fail' disagrees"),
                       ("c/xfail", "fail over 3 realisations (expected, within")):
        got = rows.get(name, {}).get("verdict", "")
        check(got.startswith(want), f"{name}: verdict {got!r}, expected to start {want!r}")
    measured = rows.get("c/pass", {}).get("measured", "")
    check("\u00b1 0.0248" in measured and "mean of n = 3" in measured,
          f"c/pass: the measured cell {measured!r} lacks the mean's interval (+- 0.0248) and n")
    check("1 undecided" in page and "realisations (particles.seed [1, 2, 3]" in page,
          "the header does not give the realisations and the undecided count")
    check("Undecided records" in page and "c/undecided" in page.split("Undecided records")[1][:400],
          "the undecided records are not listed")
    for i in range(1, 6):
        assert_png(os.path.join(directory, "report-figures", f"fig{i}.png"))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--check", choices=("fixture", "missing", "bare", "untrusted", "ensemble"),
                        required=True)
    parser.add_argument("--work", required=True, help="scratch folder for copies and output")
    args = parser.parse_args()
    os.makedirs(args.work, exist_ok=True)
    {"fixture": check_fixture, "missing": check_missing, "bare": check_bare,
     "untrusted": check_untrusted, "ensemble": check_ensemble}[args.check](args.work)
    if failures:
        print(f"{len(failures)} check(s) failed")
        return 1
    print(f"check {args.check}: all assertions hold")
    return 0


if __name__ == "__main__":
    sys.exit(main())
