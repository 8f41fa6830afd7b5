#!/usr/bin/python3
"""fluidbed_report: the HTML validation report of a fluidbed results folder.

    /usr/bin/python3 reports/fluidbed_report.py DIR [--out OUTDIR]

Reads DIR/results.json (a `fluidbed verify` suite), DIR/cases/*/timeseries.csv,
DIR/theory/*.json and, where present, DIR/trade/results.json, DIR/extremes/results.json and
DIR/bench/*.json. Writes OUTDIR/report.html (self-contained: figures embedded as base64 PNG,
inline CSS) and OUTDIR/report-figures/*.png; OUTDIR defaults to DIR. Reads result files only.
Exit status: 0 on success, 2 when DIR holds no readable results.json.
"""

import argparse
import base64
import datetime
import html
import math
import os
import sys

sys.dont_write_bytecode = True  # keep the source tree clean of __pycache__
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import report_data as rd  # noqa: E402
import report_figures as rf  # noqa: E402

EXIT_BAD_INPUT = 2

CSS = """
body { font-family: sans-serif; max-width: 1200px; margin: 1em auto; padding: 0 1em;
       color: #222; line-height: 1.35; }
h1 { border-bottom: 2px solid #444; }
h2 { border-bottom: 1px solid #aaa; margin-top: 2em; }
table { border-collapse: collapse; font-size: 0.85em; margin: 0.5em 0 1em; }
th, td { border: 1px solid #ccc; padding: 2px 6px; text-align: left; vertical-align: top; }
th { background: #eee; }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
tr.pass td.verdict { background: #c8e6c9; }
tr.regression td.verdict { background: #ef9a9a; font-weight: bold; }
tr.expected-fail td.verdict { background: #ffe0b2; }
tr.info td.verdict { background: #e0e0e0; }
tr.undecided td.verdict { background: #fff59d; }
tr.improvement td.verdict { background: #bbdefb; font-weight: bold; }
tr.stable-accurate td.outcome { background: #c8e6c9; }
tr.refused td.outcome { background: #bbdefb; }
tr.stopped td.outcome { background: #ffe0b2; }
tr.unstable-undetected td.outcome { background: #ef5350; color: white; font-weight: bold; }
tr.highlight td { background: #ffcdd2; }
tr.front td { font-weight: bold; }
.nodata { color: #555; font-style: italic; background: #f5f5f5; padding: 0.4em 0.8em;
          border-left: 4px solid #bbb; }
.banner { background: #c62828; color: white; font-weight: bold; padding: 0.8em 1em;
          font-size: 1.1em; border-radius: 4px; }
figure { margin: 1em 0 2em; }
figure img { max-width: 100%; border: 1px solid #ddd; }
figcaption { font-size: 0.85em; color: #333; max-width: 900px; }
details summary { cursor: pointer; color: #1565c0; }
.synthetic { background: #fff3cd; padding: 0.4em 0.8em; border-left: 4px solid #f0ad4e; }
"""


def esc(value):
    """HTML-escaped text of any value."""
    return html.escape("" if value is None else str(value))


def no_data(what_to_run):
    """The plain statement of a section without data."""
    return (f'<p class="nodata">no data in this results folder (run {esc(what_to_run)} '
            "to produce it)</p>")


def table(headers, rows, table_id=None, row_classes=None, row_attrs=None):
    """An HTML table; cells are already-escaped HTML strings ('num:' prefix right-aligns)."""
    id_attr = f' id="{table_id}"' if table_id else ""
    out = [f"<table{id_attr}>",
           "<thead><tr>" + "".join(f"<th>{esc(h)}</th>" for h in headers) + "</tr></thead>",
           "<tbody>"]
    for i, row in enumerate(rows):
        cls = row_classes[i] if row_classes else ""
        attrs = row_attrs[i] if row_attrs else ""
        cells = []
        for cell in row:
            if isinstance(cell, tuple):  # (css class, html)
                cells.append(f'<td class="{cell[0]}">{cell[1]}</td>')
            else:
                cells.append(f"<td>{cell}</td>")
        out.append(f'<tr class="{cls}" {attrs}>' + "".join(cells) + "</tr>")
    out.append("</tbody></table>")
    return "\n".join(out)


def embed(path, caption, alt):
    """A <figure> with the PNG at `path` embedded as a data URI."""
    with open(path, "rb") as f:
        data = base64.b64encode(f.read()).decode("ascii")
    return (f'<figure><img alt="{esc(alt)}" src="data:image/png;base64,{data}">'
            f"<figcaption>{esc(caption)}</figcaption></figure>")


# --- 1. Header ---------------------------------------------------------------------------


def campaign_text(campaign):
    """The run that produced a folder's cases (results.json's campaign block), in words."""
    if not isinstance(campaign, dict) or not isinstance(campaign.get("wall_s"), (int, float)):
        return "not recorded"
    text = f"{rd.fmt_seconds(campaign['wall_s'])} of wall"
    for key, label in (("commit", "commit"), ("jobs", "jobs"), ("started_utc", "started")):
        if campaign.get(key) is not None:
            text += f", {label} {campaign[key]}"
    if campaign.get("resumes"):
        text += f", resumed {campaign['resumes']} time(s)"
    if campaign.get("wall_complete") is False:
        text += " (an interrupted part's wall not recorded)"
    return text


def realisations_text(results):
    """How many realisations the records are over, and how they are judged."""
    if not rd.is_ensemble(results):
        seed = results.get("seed")
        return ("one realisation" + (f" (particles.seed = {seed})" if seed is not None else "")
                + ": each record's verdict is that one run's")
    return (f"{results['realisations']} realisations (particles.seed {results.get('seeds')}, "
            "folders seed-<s>/): each record's verdict is the 95 % Student's t interval of its "
            "mean deviation from theory (pass inside the tolerance, fail outside, undecided "
            "across it), recomputed here from the realisations; the figures draw every "
            "realisation and the mean's interval, and Figs. 2 and 4 the first seed's bed heights with "
            "the other seeds' as thin lines")


def section_header(results, directory):
    """Suite, commit, date, closure, wall time, counts and the run-metadata table."""
    counts = rd.record_counts(results)
    written = datetime.datetime.now().astimezone().strftime("%Y-%m-%d %H:%M %Z")
    parts = [f"<h1>fluidbed validation report: suite {esc(results.get('suite', '?'))}</h1>",
             "<table id=\"summary\"><tbody>"]
    for key, value in (
            ("results folder", os.path.abspath(directory)),
            ("suite", results.get("suite")),
            ("commit", results.get("commit")),
            ("report written", written),
            ("closure", results.get("closure")),
            ("total wall time", rd.fmt_seconds(results.get("wall_s"))
             + (" (a rescore of stored cases)" if results.get("rescored") else "")),
            ("the run that produced the cases", campaign_text(results.get("campaign"))),
            ("jobs", results.get("jobs")),
            ("realisations", realisations_text(results)),
            ("records", f"{counts['total']} records: {counts['passed']} pass as expected, "
                        f"{counts['expected_failures']} expected failures, "
                        f"{counts['regressions']} failures (regressions), "
                        f"{counts['improvements']} improvements, "
                        f"{counts['informational']} informational (not scored), "
                        f"{counts['undecided']} undecided (need more realisations); verdicts "
                        "recomputed from "
                        f"measured, theory and tolerance, {counts['disagreements']} stored "
                        "verdict(s) disagree")):
        parts.append(f"<tr><th>{esc(key)}</th><td>{esc(value)}</td></tr>")
    parts.append("</tbody></table>")
    if counts["regressions"]:
        parts.append(f'<p class="banner">{counts["regressions"]} regression(s): expected '
                     "passes that failed (see the scorecard)</p>")
    if counts["disagreements"]:
        parts.append(f'<p class="banner">{counts["disagreements"]} stored verdict(s) disagree '
                     "with the numbers they come from (see the scorecard)</p>")
    undecided = [r for r in results.get("cases", []) if rd.outcome_label(r)[0] == "undecided"]
    if undecided:
        items = "".join(f"<li>{esc(r.get('name'))}: {esc(rd.outcome_label(r)[1])}</li>"
                        for r in undecided)
        parts.append(f"<p>Undecided records (their interval straddles the tolerance):</p><ul>{items}</ul>")
    runs = results.get("runs") or {}
    if runs:
        rows = []
        for case, run in runs.items():
            grid = run.get("grid")
            rows.append([
                esc(case), esc(run.get("scene")), ("num", esc(run.get("particles"))),
                esc("x".join(str(g) for g in grid) if isinstance(grid, list) else grid),
                ("num", esc(rd.fmt_number(run.get("dt")))),
                ("num", esc(rd.fmt_number(run.get("dt_cfd")))),
                ("num", esc(run.get("coupling_interval"))), esc(run.get("voidage_method")),
                ("num", esc(rd.fmt_number(run.get("E")))),
                ("num", esc(rd.fmt_number(run.get("eps0")))),
                ("num", esc(rd.fmt_number(run.get("simulated_s")))),
                ("num", esc(rd.fmt_number(run.get("wall_s")))),
                ("num", esc(rd.fmt_number(run.get("max_mass_balance"), 2))),
                ("num", esc(rd.fmt_number(run.get("max_momentum_balance"), 2))),
            ])
        parts.append("<h3>Runs</h3>")
        parts.append(table(["case", "scene", "particles", "grid", "dt (s)", "dt_cfd (s)",
                            "coupling interval", "voidage method", "E (Pa)", "eps0",
                            "simulated (s)", "wall (s)", "max mass balance",
                            "max momentum balance"], rows, table_id="runs"))
    else:
        parts.append('<p class="nodata">no run metadata in results.json</p>')
    return "\n".join(parts)


# --- 2. Figures --------------------------------------------------------------------------


def section_figures(results, directory, fig_dir):
    """The paper's Figs. 1-5 and the fluidization curves, each always written."""
    others = rd.other_seed_directories(results, directory)
    directory = rd.seed_directory(results, directory)  # a --seeds run: its first realisation
    water = rd.load_theory(directory, "water-glass")
    air = rd.load_theory(directory, "alumina-air")
    specs = [
        ("fig1.png", "Fig. 1", "Water-glass steady-state voidage versus fluid velocity (log-log)",
         lambda p: rf.figure1(results, water, p)),
        ("fig2.png", "Fig. 2", "Water-glass transient bed height after the velocity step",
         lambda p: rf.figure2(results, directory, p, others)),
        ("fig3.png", "Fig. 3", "Alumina-air steady voidage versus gas velocity (error bars "
         "\u00b12 std)", lambda p: rf.figure3(results, air, p)),
        ("fig4.png", "Fig. 4", "Alumina-air transient height after the velocity change",
         lambda p: rf.figure4(results, directory, air, p, others)),
        ("fig5.png", "Fig. 5", "Dynamic (rain-down) shock speed versus excess velocity",
         lambda p: rf.figure5(results, air, p)),
        ("curves.png", "Fluidization curves", "Pressure drop versus inlet velocity, rising and "
         "falling (beyond the paper)", lambda p: rf.figure_curves(results, p)),
    ]
    parts = ["<h2 id=\"figures\">Figures</h2>"]
    for file_name, label, title, draw in specs:
        path = os.path.join(fig_dir, file_name)
        caption = draw(path)
        parts.append(f"<h3 id=\"{label.replace('. ', '').replace(' ', '-').lower()}\">{esc(label)}: {esc(title)}</h3>")
        parts.append(embed(path, f"{label} {caption}", label))
    return "\n".join(parts)


# --- 3. Scorecard ------------------------------------------------------------------------


def ensemble_text(record, unit):
    """' +- h (n = N: v1, v2, ...)' for a record with realisations: the mean's 95 % interval."""
    ens = rd.ensemble_of(record)
    if ens is None or ens.get("half_width") is None:
        return ""
    values = ", ".join(rd.fmt_quantity(v, unit) for v in ens["values"])
    return (f" ± {rd.fmt_quantity(ens['half_width'], unit)} (mean of n = {ens['n']}: "
            f"{values})")


def section_scorecard(results):
    """One row per record, in results.json order."""
    records = results.get("cases", [])
    parts = ["<h2 id=\"scorecard\">Scorecard</h2>"]
    if not records:
        parts.append(no_data("fluidbed verify --suite quick --out DIR"))
        return "\n".join(parts)
    parts.append("<p>Velocities in mm/s (stored in m/s), numbers to 4 significant digits. "
                 "Green: pass as expected; orange: an expected fail, or a scatter-limited "
                 "record (its seeds straddle the tolerance) that fails within its seeds' "
                 "range; red: a regression (an expected pass that fails, a scatter-limited "
                 "record off its range); grey: informational, measured and not scored; blue: an improvement (an expected fail that "
                 "passes); yellow: undecided (realisations whose mean's interval straddles "
                 "the tolerance). With realisations the measured value is their mean ± "
                 "its 95 % interval.</p>")
    rows, classes, attrs = [], [], []
    for r in records:
        unit = r.get("unit", "")
        cls, verdict = rd.outcome_label(r)
        reason = r.get("tolerance_reason") or ""
        expected = esc(r.get("expected", ""))
        if r.get("expected_reason"):
            expected += (f"<details><summary>why</summary>{esc(r['expected_reason'])}"
                         "</details>")
        if r.get("run_error"):
            reason = f"{reason}\ncase failed to run: {r['run_error']}".strip()
        rows.append([
            ("case", esc(r.get("case"))), ("quantity", esc(r.get("quantity"))),
            ("num measured", esc(rd.fmt_quantity(r.get("measured"), unit))
             + esc(ensemble_text(r, unit))),
            ("num theory", esc(rd.fmt_quantity(r.get("theory"), unit))),
            ("num paper", esc(rd.fmt_quantity(r.get("paper"), unit))),
            ("unit", esc(rd.display_unit(unit))),
            ("num error", esc(rd.fmt_error(r.get("error"), r.get("error_kind"), unit))),
            ("num tolerance", esc(rd.fmt_error(r.get("tolerance"), r.get("error_kind"), unit))),
            ("verdict", esc(verdict)), ("expected", expected),
            ("reason", f"<details><summary>tolerance reason</summary>"
                       f"<pre style=\"white-space: pre-wrap\">{esc(reason)}</pre></details>"
             if reason else ""),
        ])
        classes.append(cls)
        attrs.append(f'data-name="{esc(r.get("name"))}" '
                     f'data-pass="{"true" if r.get("pass") else "false"}"')
    parts.append(table(["case", "quantity", "measured", "theory", "paper", "unit", "error",
                        "tolerance", "pass/fail", "expected", "tolerance reason"],
                       rows, "scorecard", classes, attrs))
    return "\n".join(parts)


def section_cost(results, directory):
    """Per case run: its particle-steps, the wall time measured and the suite's estimate (the
    scene's cost per particle-step, in each record's run info), and the sums."""
    parts = ["<h2 id=\"cost\">Cost of the runs</h2>"]
    runs = {}
    for r in results.get("cases", []):
        case, run = r.get("case"), r.get("run")
        if (not isinstance(run, dict) or case in runs
                or not os.path.isdir(os.path.join(directory, "cases", str(case)))):
            continue
        runs[case] = run
    if not runs:
        parts.append(no_data("a fluidbed verify suite into DIR"))
        return "\n".join(parts)

    def num(run, key):
        v = run.get(key)
        return float(v) if isinstance(v, (int, float)) and math.isfinite(v) else None

    rows, total_wall, total_est, bases = [], 0.0, 0.0, set()
    for case, run in runs.items():
        wall, est, steps = num(run, "wall_s"), num(run, "estimated_wall_s"), num(run, "particle_steps")
        total_wall += wall or 0.0
        total_est += est or 0.0
        if run.get("estimate_basis"):
            bases.add(str(run["estimate_basis"]))
        ns = wall / steps * 1e9 if wall and steps else None
        rows.append([("case", esc(case)), ("num", esc(run.get("particles"))),
                     ("num", esc(rd.fmt_number(num(run, "dt")))),
                     ("num", esc(rd.fmt_number(num(run, "simulated_s")))),
                     ("num", esc(rd.fmt_number(steps))),
                     ("num", esc(rd.fmt_number(wall))), ("num", esc(rd.fmt_number(ns))),
                     ("num", esc(rd.fmt_number(est) if est is not None else "-")),
                     ("num", esc(rd.fmt_number(wall / est) if wall and est else "-"))])
    rows.append([("case", "<b>all</b> (the sum of the cases)"), ("num", ""), ("num", ""),
                 ("num", ""), ("num", ""),
                 ("num", esc(rd.fmt_number(total_wall))), ("num", ""),
                 ("num", esc(rd.fmt_number(total_est) if total_est else "-")), ("num", "")])
    campaign = results.get("campaign")
    if isinstance(campaign, dict) and isinstance(campaign.get("wall_s"), (int, float)):
        jobs = campaign.get("jobs")
        rows.append([("case", "<b>the run's wall</b>" + (f" ({esc(jobs)} at a time)" if jobs else "")),
                     ("num", ""), ("num", ""), ("num", ""), ("num", ""),
                     ("num", esc(rd.fmt_number(float(campaign["wall_s"])))), ("num", ""),
                     ("num", ""), ("num", "")])
    parts.append("<p>Wall seconds per case as measured (packing included, each case on its "
                 "own core or sharing it, as it ran) and as estimated from its particle-steps "
                 "at the cost per particle-step of its scene (below; packing not included; only "
                 "for the paper's bed sizes, where that cost was measured). A ratio above 1: the "
                 "case ran slower than the model, for example beside other work.</p>")
    parts.append(table(["case", "particles", "dt (s)", "simulated (s)", "particle-steps",
                        "wall (s)", "ns per particle-step", "estimated wall (s)",
                        "measured / estimated"], rows, "cost"))
    if bases:
        parts.append("<p>Cost model: " + "; ".join(esc(b) for b in sorted(bases)) + ".</p>")
    return "\n".join(parts)


# --- 4. Speed-accuracy trade -------------------------------------------------------------


def settings_change(entry, base_entry):
    """What a run changes against the base run's settings, e.g. 'dt=1e-05 (base 5e-06)'."""
    settings = entry.get("settings") or {}
    base_settings = (base_entry or {}).get("settings") or {}
    def shown(key, value):
        return rd.settings_text({key: value})[len(key) + 1:]

    changes = [f"{key}={shown(key, value)} (base "
               + (f"{shown(key, base_settings[key])})" if key in base_settings
                  else "not recorded)")
               for key, value in settings.items() if base_settings.get(key) != value]
    return ", ".join(changes) if changes else "the base settings"


MEASURE_WORDS = {  # what a budget is measured against, per error_measure()
    "estimate": "estimated error against the all-finest run",
    "finest": "error against the finest run of its own knob (these results carry no "
              "error_estimate)",
    "mixed": "estimated error against the all-finest run where the run has one, else error "
             "against the finest run of its own knob",
}
ERROR_NAMES = {"estimate": "estimated error", "finest": "|error vs the finest of its knob|",
               "mixed": "error"}


def budget_text(budgets):
    names = [f"{100 * b:.0f} %" for b in budgets]
    return names[0] if len(names) == 1 else ", ".join(names[:-1]) + " and " + names[-1]


def recommendation_text(base, recs, base_entry, measure, convergence=()):
    """The plain-language recommendation of one base case, computed from `recs`.

    Returns [(budgets or None, case named or None, line)]: the first line describes the base
    run; budgets that lead to the same run (or to none) are merged into one line. A budget at
    which the study is not converged (rd.converged_at) gets no advice but says why.
    """
    lines = []
    error_name = ERROR_NAMES[measure]
    base_point = recs[0]["base_point"] if recs else None
    if base_entry is not None and not rd.trade_usable(base_entry):
        lines.append((None, None, f"Base run of {base}: {base_entry.get('case')} did not "
                      f"finish ({base_entry.get('outcome', 'no measurement')})."))
    elif base_entry is not None:
        text = (f"Base run of {base}: {base_entry.get('case')} "
                f"({rd.fmt_seconds(base_entry['wall_s'])} wall; "
                f"{rd.settings_text(base_entry.get('settings'))})")
        if base_point is not None:
            text += f"; its {error_name} is {rd.fmt_percent(base_point['error'])}"
            if not base_point["estimated"]:
                text += " (the largest over its knobs)"
        lines.append((None, None, text + "."))
    lines.append((None, None, f"Budgets are on the {MEASURE_WORDS[measure]}."))
    groups = []  # [(list of budgets, rec)], consecutive budgets with the same run merged
    for rec in recs:
        ok, worst = rd.converged_at(convergence, rec["budget"])
        if not ok:
            n = worst["next"]
            lines.append(([rec["budget"]], None, (
                f"Within {100 * rec['budget']:.0f} %: no advice, not converged: refining "
                f"{worst['knob']} from {rd.setting_label(n)} ({n.get('case')}) to "
                f"{rd.setting_label(worst['finest'])} ({worst['finest'].get('case')}) changes "
                f"{worst['finest'].get('quantity', 'the quantity')} by "
                f"{rd.fmt_percent(worst['change'])}, more than half the budget; a finer "
                "study is needed before its errors can be trusted at this budget.")))
            continue
        if groups and groups[-1][1]["point"] is rec["point"]:
            groups[-1][0].append(rec["budget"])
        else:
            groups.append(([rec["budget"]], rec))
    for budgets, rec in groups:
        budget = budget_text(budgets)
        p = rec["point"]
        if p is None:
            names = [f"{100 * b:.0f} %" for b in budgets]
            either = names[0] if len(names) == 1 else ", ".join(names[:-1]) + " or " + names[-1]
            text = f"No run of this study is within {either}"
            if base_point is not None:
                text += (f": the base run's {error_name} is "
                         f"{rd.fmt_percent(base_point['error'])}")
            else:
                text += ": the base run has no error to compare"
            lines.append((budgets, None, text + "."))
            continue
        e = p["entry"]
        text = (f"Within {budget}: the cheapest run is {p['case']} ({p['label']}), "
                f"{rd.fmt_seconds(p['wall_s'])} wall, {error_name} {rd.fmt_percent(p['error'])}")
        if (not p["is_base"] and p["estimated"]
                and isinstance(e.get("error_finest"), (int, float))):
            text += f" (vs the finest of its knob {rd.fmt_percent(e['error_finest'])})"
        if p["error_pbm"] is not None:
            text += f", vs the PBM {rd.fmt_percent(p['error_pbm'])}"
        if p["is_base"]:
            text += "; that is the base run itself"
        elif rec["speedup"] is not None:
            if rec["speedup"] >= 1:
                text += f"; {rec['speedup']:.2f}x faster than the base run"
            else:
                text += f"; {1 / rec['speedup']:.2f}x slower than the base run"
        if not p["is_base"]:
            text += f". Settings: {settings_change(e, base_entry)}"
        lines.append((budgets, p["case"], text + "."))
    return lines


MEASURE_NOTES = {
    "finest": "These results carry no error_estimate (written before it existed): the front, "
              "the plot and the budgets below use |error_finest|, which compares only runs of "
              "the same knob.",
    "mixed": "Only some of these runs carry an error_estimate; the others are ranked by "
             "|error_finest|, so runs of different knobs are not all compared on the same "
             "footing.",
}


def section_trade(directory, fig_dir, figure_files):
    """Per base case: the trade figure, the Pareto front, the table, the recommendation."""
    parts = ["<h2 id=\"trade\">Speed-accuracy trade</h2>"]
    data = rd.load_optional_json(os.path.join(directory, "trade", "results.json"))
    trade = (data or {}).get("trade") or []
    if not trade:
        parts.append(no_data("the speed-accuracy trade suite into DIR/trade"))
        return "\n".join(parts)
    if data.get("synthetic"):
        parts.append(f'<p class="synthetic">{esc(data.get("synthetic_note", "synthetic data"))}</p>')
    parts.append(
        "<p>Errors (all relative). <b>error_estimate</b> (column \"estimated error (all knobs "
        "finest)\") is the run's estimated error against a run with <i>every</i> knob at its "
        "finest setting, under the first-order model that the knobs' errors add: for a run "
        "that turns knob K, |error_finest of the run| plus, for every other knob j, "
        "|error_finest of the base run in knob j's sweep|; for the base run, the sum of its "
        "|error_finest| over all knobs. It is relative to the finest settings this study "
        "tried, not to a converged answer: what the finest settings themselves miss, and any "
        "interaction between knobs, is not in it. <b>error_finest</b> (column \"error vs "
        "finest of its knob\") is against the finest run of the same knob's sweep only (0 for "
        "that run), so on its own it compares only runs of the same knob. <b>error_pbm</b> is "
        "against the Particle Bed Model. The Pareto front (runs that no other run beats in "
        "both wall time and estimated error), the plot and the recommendations use "
        "error_estimate (|error_finest| for results without it). The base run is listed in "
        "the table once per knob; everywhere else it counts once, as \"base\".</p>")
    for base in rd.trade_bases(trade):
        entries = [e for e in trade if e.get("base", "?") == base]
        points = rd.trade_points(entries)
        measure = rd.error_measure(points)
        front = rd.pareto_front(points)
        base_entry = rd.base_run(entries)
        safe = "".join(c if c.isalnum() or c in "-_." else "_" for c in base)
        file_name = f"trade-{safe}.png"
        path = os.path.join(fig_dir, file_name)
        rf.trade_figure(base, points, front, measure, path)
        figure_files.append(file_name)
        parts.append(f"<h3>{esc(base)}</h3>")
        if measure in MEASURE_NOTES:
            parts.append(f'<p class="nodata" id="measure-{esc(safe)}">{esc(MEASURE_NOTES[measure])}</p>')
        y_text = ("estimated error against the all-finest run" if measure == "estimate"
                  else "|error vs the finest run of its knob|" if measure == "finest"
                  else "estimated error, else |error vs the finest of its knob|")
        parts.append(embed(path, f"{base}: {y_text} (filled; the base run once, black) and "
                           "|error vs the PBM| (open) against wall time; labels knob=value; "
                           "the grey step line is the Pareto front. Refused runs are only in "
                           "the table.", f"trade {base}"))
        parts.append("<p>Pareto front (cheapest first):</p>")
        parts.append(f'<ol class="pareto" id="pareto-{esc(safe)}" data-base="{esc(base)}">')
        for p in front:
            parts.append(f'<li data-case="{esc(p["case"])}" data-knob="{esc(p["knob"])}" '
                         f'data-value="{esc(p["entry"].get("value"))}">{esc(p["case"])} '
                         f"({esc(p['label'])}): {esc(rd.fmt_seconds(p['wall_s']))}, "
                         f"{esc(ERROR_NAMES[measure])} {esc(rd.fmt_percent(p['error']))}</li>")
        parts.append("</ol>")
        parts.append("<p><b>Recommendation</b> (computed from these runs):</p>")
        parts.append(f'<ul class="recommendation" id="recommend-{esc(safe)}">')
        recs = rd.recommendations(points, base_entry)
        convergence = rd.trade_convergence(entries)
        parts.append("<p>Convergence check (advice at budget B needs every knob's two finest "
                     f"runs within {rd.CONVERGENCE_FRACTION:g} B of each other):</p>")
        conv_rows = []
        for c in convergence:
            f, n = c["finest"], c["next"]
            conv_rows.append([esc(c["knob"]), esc(f.get("case") if f else "-"),
                              esc(n.get("case") if n else "-"),
                              ("num", esc(rd.fmt_percent(c["change"]) if c["change"] is not None
                                          else "a choice of method, not a refinement"
                                          if c.get("categorical") else "no second run"))])
        parts.append(table(["knob", "finest run", "next finest", "change"], conv_rows,
                           table_id=f"convergence-{safe}"))
        for budgets, case, line in recommendation_text(base, recs, base_entry, measure,
                                                       convergence):
            attrs = ""
            if budgets is not None:
                attrs = (f' data-budgets="{" ".join(f"{100 * b:g}" for b in budgets)}" '
                         f'data-case="{esc(case or "")}"')
            parts.append(f"<li{attrs}>{esc(line)}</li>")
        parts.append("</ul>")
        rows, classes = [], []
        front_cases = {p["case"] for p in front}
        for e in entries:
            unit = e.get("unit", "")
            refused = e.get("outcome") == "refused"
            estimate = e.get("error_estimate")
            rows.append([
                esc(e.get("case")), esc(e.get("knob")), esc(e.get("value")),
                "base" if e.get("is_base") else "", esc(e.get("quantity")),
                ("num", esc(rd.fmt_quantity(e.get("measured"), unit))),
                ("num", esc(rd.fmt_quantity(e.get("theory"), unit))), esc(rd.display_unit(unit)),
                ("num", esc(rd.fmt_percent(e.get("error_pbm")))),
                ("num", esc(rd.fmt_percent(e.get("error_finest")))),
                ("num", esc(rd.fmt_percent(estimate if rd.has_error_estimate(e) else None))),
                ("num", esc(rd.fmt_number(e.get("wall_s")))),
                ("num", esc(rd.fmt_number(e.get("particle_steps")))),
                esc(rd.settings_text(e.get("settings"))),
                esc(("refused: " + str(e.get("message", ""))) if refused
                    else e.get("outcome", "ran")),
            ])
            on_front = rd.trade_usable(e) and e.get("case") in front_cases
            classes.append("front" if on_front else ("refused" if refused else ""))
        parts.append(table(["case", "knob", "value", "", "quantity", "measured", "theory",
                            "unit", "error vs PBM", "error vs finest of its knob",
                            "estimated error (all knobs finest)", "wall (s)",
                            "particle-steps", "settings", "outcome"], rows,
                           f"trade-table-{safe}", classes))
    return "\n".join(parts)


# --- 5. Stability at the extremes --------------------------------------------------------

EXTREME_OUTCOMES = ("stable-accurate", "refused", "stopped", "unstable-undetected")


def section_extremes(directory, fig_dir, figure_files):
    """The extremes matrix: counts, a banner for undetected instabilities, the table."""
    parts = ["<h2 id=\"extremes\">Stability at the extremes</h2>"]
    data = rd.load_optional_json(os.path.join(directory, "extremes", "results.json"))
    entries = (data or {}).get("extremes") or []
    if not entries:
        parts.append(no_data("the stability-at-the-extremes matrix into DIR/extremes"))
        return "\n".join(parts)
    if data.get("synthetic"):
        parts.append(f'<p class="synthetic">{esc(data.get("synthetic_note", "synthetic data"))}</p>')
    bad = [e for e in entries if e.get("outcome") == "unstable-undetected"]
    if bad:
        parts.append('<p class="banner" id="unstable-banner">A bug: '
                     f"{len(bad)} run(s) went unstable without the solver noticing "
                     f"({esc(', '.join(str(e.get('case')) for e in bad))}). A run must be "
                     "refused, stopped, or stable and accurate.</p>")
    counts = {o: sum(1 for e in entries if e.get("outcome") == o) for o in EXTREME_OUTCOMES}
    others = len(entries) - sum(counts.values())
    count_text = ", ".join(f"{o}: {n}" for o, n in counts.items())
    if others:
        count_text += f", other: {others}"
    parts.append(f'<p id="extremes-counts">{len(entries)} runs: {esc(count_text)}.</p>')
    path = os.path.join(fig_dir, "extremes.png")
    rf.extremes_figure(entries, path)
    figure_files.append("extremes.png")
    parts.append(embed(path, "Wall time of each extremes run, coloured by outcome.", "extremes"))
    rows, classes = [], []
    for e in entries:
        check = e.get("check")
        if check:
            check_text = (f"{check.get('quantity')}: {rd.fmt_number(check.get('measured'))} vs "
                          f"{rd.fmt_number(check.get('reference'))}, error "
                          f"{rd.fmt_percent(check.get('error'), 1)} (tolerance "
                          f"{rd.fmt_percent(check.get('tolerance'), 1)})")
        else:
            check_text = "\u2014"
        outcome = e.get("outcome", "?")
        expected = e.get("expected_outcome", "")
        mark = "" if not expected or expected == outcome else " (unexpected)"
        rows.append([esc(e.get("case")), esc(e.get("edge")), esc(e.get("setting")),
                     esc(expected), ("outcome", esc(outcome + mark)), esc(e.get("message")),
                     esc(check_text), ("num", esc(rd.fmt_number(e.get("wall_s"))))])
        classes.append(outcome)
    parts.append(table(["case", "edge", "setting", "expected", "outcome", "message", "check",
                        "wall (s)"], rows, "extremes-table", classes))
    return "\n".join(parts)


# --- 6. Performance ----------------------------------------------------------------------


def section_performance(directory, fig_dir, figure_files):
    """Benchmarks: ns per particle-step, coupling share, peer ratio, baseline comparison."""
    parts = ["<h2 id=\"performance\">Performance</h2>"]
    bench = rd.load_bench(directory)
    if bench is None:
        parts.append(no_data("the Google Benchmark cases (bm_dem_step, bm_coupled "
                             "--benchmark_out=DIR/bench/NAME.json) and "
                             "benchmarks/lammps/compare.sh"))
        return "\n".join(parts)
    synthetic = [f for f, d in bench["files"].items() if (d.get("context") or {}).get("synthetic")]
    if synthetic:
        parts.append(f'<p class="synthetic">synthetic benchmark data: {esc(", ".join(synthetic))}</p>')
    rows = rd.bench_rows(bench["files"])
    if rows:
        table_rows = [[esc(r["file"]), esc(r["name"]), esc(r["scene"]), ("num", esc(r["threads"])),
                       ("num", esc(rd.fmt_number(r["ns_per_particle_step"]))),
                       ("num", esc(rd.fmt_percent(r["fluid_share"], 1)
                                   if r["fluid_share"] is not None else "\u2014")),
                       ("num", esc(rd.fmt_number(r["particles"]))),
                       ("num", esc(f"{rd.fmt_number(r['real_time'])} {r['time_unit']}"))]
                      for r in rows]
        parts.append(table(["file", "benchmark", "scene", "threads", "ns / particle-step",
                            "fluid share", "particles", "real time"], table_rows, "bench-table"))
    else:
        parts.append('<p class="nodata">no Google Benchmark JSON in DIR/bench</p>')
    ratios = rd.coupling_ratios(rows)
    if ratios:
        parts.append("<h3>CFD and coupling share</h3>")
        parts.append(table(
            ["scene", "coupled (ns/p-step)", "DEM only (ns/p-step)", "coupled / DEM only",
             "share of the coupled step", "fluid share (timer)"],
            [[esc(c["scene"]), ("num", esc(rd.fmt_number(c["coupled"]))),
              ("num", esc(rd.fmt_number(c["dem_only"]))), ("num", esc(f"{c['ratio']:.3f}")),
              ("num", esc(rd.fmt_percent(c["share"], 1))),
              ("num", esc(rd.fmt_percent(c["fluid_share"], 1)
                          if c["fluid_share"] is not None else "\u2014"))] for c in ratios],
            "coupling-table"))
        parts.append("<p>BM_coupled over BM_dem_only on the same bed: the cost the CFD and the "
                     "coupling add to the DEM (share = 1 - DEM only / coupled).</p>")
    peer = bench["peer"]
    if peer:
        ratio = peer.get("ratio_peer_over_ours")
        parts.append("<h3>Peer comparison</h3>")
        parts.append(f"<p id=\"peer\">{esc(peer.get('peer'))} on {esc(peer.get('scene'))} "
                     f"(dt = {esc(rd.fmt_number(peer.get('dt')))} s, {esc(peer.get('steps'))} "
                     f"steps): ours {esc(rd.fmt_number(peer.get('ours_ns_per_particle_step')))}, "
                     f"peer {esc(rd.fmt_number(peer.get('peer_ns_per_particle_step')))} ns per "
                     f"particle-step; peer / ours = "
                     f"{esc(f'{ratio:.2f}' if isinstance(ratio, (int, float)) else ratio)} "
                     f"(above 1: we are faster).</p>")
    if rows or peer:
        path = os.path.join(fig_dir, "perf.png")
        rf.perf_figure(rows, peer, path)
        figure_files.append("perf.png")
        parts.append(embed(path, "ns per particle-step per benchmark (blue: DEM step, orange: "
                           "coupled / DEM-only intervals, red: the peer code).", "performance"))
    compare = bench["compare"]
    parts.append("<h3>Baseline comparison</h3>")
    if compare:
        threshold = compare.get("threshold", rd.DEFAULT_REGRESSION_THRESHOLD)
        regressions = compare.get("regressions") or []
        parts.append(f"<p>Baseline {esc(compare.get('baseline'))}; threshold "
                     f"{esc(rd.fmt_percent(threshold, 0))} slower; "
                     f"{len(regressions)} regression(s).</p>")
        compare_rows = compare.get("rows") or regressions
        table_rows, classes = [], []
        for r in compare_rows:
            change = r.get("change")
            table_rows.append([esc(r.get("name")), ("num", esc(rd.fmt_number(r.get("baseline")))),
                               ("num", esc(rd.fmt_number(r.get("current")))),
                               ("num", esc(rd.fmt_percent(change, 1)))])
            is_regression = isinstance(change, (int, float)) and change > threshold
            classes.append("highlight" if is_regression else "")
        parts.append(table(["benchmark", "baseline", "current", "change"], table_rows,
                           "compare-table", classes))
    else:
        parts.append(no_data("the benchmark baseline comparison into DIR/bench/compare.json"))
    return "\n".join(parts)


# --- Main --------------------------------------------------------------------------------


def write_report(directory, out_dir):
    """Write out_dir/report.html and out_dir/report-figures/*.png; returns the figure names."""
    results = rd.load_results(directory)
    fig_dir = os.path.join(out_dir, "report-figures")
    os.makedirs(fig_dir, exist_ok=True)
    figure_files = [f"fig{i}.png" for i in range(1, 6)]
    body = [section_header(results, directory),
            section_figures(results, directory, fig_dir),
            section_scorecard(results),
            section_cost(results, directory),
            section_trade(directory, fig_dir, figure_files),
            section_extremes(directory, fig_dir, figure_files),
            section_performance(directory, fig_dir, figure_files)]
    page = ("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            f"<title>fluidbed report: {esc(results.get('suite'))} "
            f"{esc(results.get('commit'))}</title><style>{CSS}</style></head><body>\n"
            + "\n".join(body) + "\n</body></html>\n")
    with open(os.path.join(out_dir, "report.html"), "w", encoding="utf-8") as f:
        f.write(page)
    return figure_files


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("dir", metavar="DIR", help="results folder (holds results.json)")
    parser.add_argument("--out", metavar="OUTDIR", help="write the report here (default DIR)")
    args = parser.parse_args(argv)
    out_dir = args.out or args.dir
    try:
        figures = write_report(args.dir, out_dir)
    except rd.ReportInputError as e:
        print(f"fluidbed_report: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT
    print(f"fluidbed_report: wrote {os.path.join(out_dir, 'report.html')} and "
          f"{len(figures)} figures in {os.path.join(out_dir, 'report-figures')}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
