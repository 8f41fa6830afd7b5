"""Reading a fluidbed results folder, and the pure computations of the report.

Everything here works on plain Python data (dicts from the JSON files, lists of floats) and
knows nothing of HTML or matplotlib, so that it can be read and checked on its own. SI units
throughout; conversion to mm/s happens only in the display helpers at the end.
"""

import csv
import glob
import json
import math
import os
import sys

# --- Units and display -------------------------------------------------------------------

MM_PER_M = 1e3  # velocities are stored in m/s and shown in mm/s
DISPLAY_DIGITS = 4  # significant digits of every number the report shows (the checker's rule)


def display_unit(unit):
    """The unit a quantity is shown in: m/s becomes mm/s, the rest is kept."""
    return "mm/s" if unit == "m/s" else (unit or "")


def display_scale(unit):
    """Factor from the stored SI value to the displayed value."""
    return MM_PER_M if unit == "m/s" else 1.0


def fmt_number(value, digits=DISPLAY_DIGITS):
    """A number with `digits` significant digits; an em dash for a missing value."""
    if value is None:
        return "\u2014"
    try:
        v = float(value)
    except (TypeError, ValueError):
        return str(value)
    if math.isnan(v):
        return "nan"
    return f"{v:.{digits}g}"


def fmt_quantity(value, unit):
    """A stored SI value as displayed: velocities in mm/s, 4 significant digits."""
    if value is None:
        return fmt_number(None)
    return fmt_number(float(value) * display_scale(unit))


def fmt_error(error, kind, unit):
    """An error or tolerance: relative ones as a percentage, absolute ones in display units."""
    if error is None:
        return fmt_number(None)
    if kind == "relative":
        return f"{100.0 * float(error):.1f} %"
    text = fmt_quantity(error, unit)
    du = display_unit(unit)
    return f"{text} {du}" if du and du != "-" else text


def fmt_percent(fraction, digits=2):
    """A fraction as a percentage with `digits` decimals; em dash when missing."""
    if fraction is None:
        return "\u2014"
    return f"{100.0 * float(fraction):.{digits}f} %"


def fmt_seconds(seconds):
    """A wall time in s, min or h, whichever reads best."""
    if seconds is None:
        return "\u2014"
    s = float(seconds)
    if s < 120:
        return f"{s:.3g} s"
    if s < 7200:
        return f"{s / 60:.3g} min"
    return f"{s / 3600:.3g} h"


# --- Reading files -----------------------------------------------------------------------


class ReportInputError(Exception):
    """The results folder cannot be reported on (no results.json, unreadable JSON)."""


def load_json(path):
    """The JSON object at `path`, or None when the file does not exist."""
    if not os.path.isfile(path):
        return None
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def load_optional_json(path):
    """Like load_json, for optional parts: an unreadable file is reported on stderr and
    treated as absent, so that one broken file does not stop the report."""
    try:
        return load_json(path)
    except (json.JSONDecodeError, UnicodeDecodeError, OSError) as e:
        print(f"fluidbed_report: ignoring {path}: {e}", file=sys.stderr)
        return None


def load_results(directory):
    """DIR/results.json; raises ReportInputError with a readable message when it is missing."""
    path = os.path.join(directory, "results.json")
    if not os.path.isfile(path):
        raise ReportInputError(
            f"no results.json in '{directory}': give the --out folder of a "
            "`fluidbed verify` run (e.g. fluidbed verify --suite quick --out DIR)")
    try:
        with open(path, encoding="utf-8") as f:
            results = json.load(f)
    except (json.JSONDecodeError, UnicodeDecodeError) as e:
        raise ReportInputError(f"{path} is not valid JSON: {e}") from e
    if not isinstance(results, dict):
        raise ReportInputError(f"{path} does not hold a JSON object")
    results.setdefault("cases", [])
    results.setdefault("runs", {})
    validate_results(results, path)
    if is_ensemble(results):
        _attach_first_realisation(results, directory)
    return results


# --- Realisations (`fluidbed verify --seeds`) ----------------------------------------------
# The folder of a --seeds run holds OUT/results.json (each record's ensemble over the seeds) and
# one suite folder per seed, OUT/seed-<s>/. The report draws every realisation's value and the
# mean's 95 % interval, and recomputes each verdict itself from the realisations (below),
# independently of the C++ (verification/scoring/src/ensemble.cpp).

# Student's t at 0.975 by degrees of freedom 1-30 (the t tables; NIST/SEMATECH 1.3.6.7.2).
T975 = [12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179,
        2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064,
        2.060, 2.056, 2.052, 2.048, 2.045, 2.042]


def t975(dof):
    """Student's t at 0.975: the table to 30 degrees of freedom, beyond it the first two terms
    of Cornish-Fisher's expansion, z + (z^3 + z) / (4 dof) (within 1e-3 from 31 on)."""
    if dof <= len(T975):
        return T975[max(1, int(dof)) - 1]
    z = 1.959964
    return z + (z ** 3 + z) / (4.0 * dof)


def is_ensemble(results):
    return isinstance(results.get("realisations"), int) and results["realisations"] > 1


def seed_directory(results, directory, seed=None):
    """The suite folder of one realisation of a --seeds run (the first seed by default); the
    folder itself for a one-realisation run."""
    if not is_ensemble(results):
        return directory
    seeds = results.get("seeds") or []
    seed = seeds[0] if seed is None and seeds else seed
    return os.path.join(directory, f"seed-{seed}")


def other_seed_directories(results, directory):
    """The suite folders of a --seeds run's realisations after the first (none otherwise)."""
    if not is_ensemble(results):
        return []
    return [os.path.join(directory, f"seed-{s}") for s in (results.get("seeds") or [])[1:]]


def _attach_first_realisation(results, directory):
    """A --seeds folder: the runs and each record's details of its first realisation (the
    figures' time series, velocities and spreads come from that one)."""
    first = load_optional_json(os.path.join(seed_directory(results, directory), "results.json"))
    if not isinstance(first, dict):
        return
    results["runs"] = first.get("runs") or {}
    by_name = {r.get("name"): r for r in first.get("cases", []) if isinstance(r, dict)}
    for r in results["cases"]:
        one = by_name.get(r.get("name")) or {}
        for key in ("details", "run", "unit"):
            if key not in r and key in one:
                r[key] = one[key]


def ensemble_of(record):
    """The report's own statistics of a record's realisations: {n, values, mean, sd,
    half_width (95 % of the mean), deviations, verdict, dev_mean, dev_half_width}; None for a
    record without realisations. The verdict (pass, fail, undecided) from the interval of the
    mean deviation d_k = (m_k - t_k)/|t_k| (relative), m_k - t_k (absolute, upper bound)."""
    e = record.get("ensemble") if isinstance(record.get("ensemble"), dict) else None
    if not e or not isinstance(e.get("measured"), list) or len(e["measured"]) < 2:
        return None
    ms, ts = e.get("measured") or [], e.get("theory") or []
    kind = record.get("error_kind", "relative")
    out = {"n": len(ms), "values": ms}
    nums = [m for m in ms if _finite(m)]
    if nums:
        out["mean"] = sum(nums) / len(nums)
        out["sd"] = (math.sqrt(sum((m - out["mean"]) ** 2 for m in nums) / (len(nums) - 1))
                     if len(nums) > 1 else 0.0)
        out["half_width"] = (t975(len(nums) - 1) * out["sd"] / math.sqrt(len(nums))
                             if len(nums) > 1 else None)
    devs = []
    for m, t in zip(ms, ts):
        if not (_finite(m) and _finite(t)) or kind not in ("relative", "absolute", "upper-bound"):
            devs = None
            break
        if kind == "relative":
            if t == 0:
                devs = None
                break
            devs.append((m - t) / abs(t))
        else:
            devs.append(m - t)
    if not devs or len(devs) != len(ms):
        passes = e.get("passes") or []
        out["verdict"] = ("pass" if passes and all(passes) else
                          "fail" if passes and not any(passes) else "undecided")
        return out
    n = len(devs)
    d = sum(devs) / n
    sd = math.sqrt(sum((x - d) ** 2 for x in devs) / (n - 1))
    hw = t975(n - 1) * sd / math.sqrt(n)
    tol = 0.0 if kind == "upper-bound" else record.get("tolerance")
    if not _finite(tol):
        out["verdict"] = "undecided"
        return out
    inside = d < 0 if kind == "upper-bound" else abs(d) <= tol
    dist = abs(d) if kind == "upper-bound" else abs(tol - abs(d))
    decided = sd == 0 or hw < dist
    out.update(deviations=devs, dev_mean=d, dev_half_width=hw,
               verdict=("pass" if inside else "fail") if decided else "undecided")
    return out


SCHEMA_VERSION = 1  # results.json "schema_version" this reader knows (absent: before it)
_RECORD_TYPES = {"name": (str,), "measured": (int, float, type(None)),
                 "theory": (int, float, type(None)), "tolerance": (int, float, type(None)),
                 "pass": (bool,), "expected": (str,), "expected_range": (list,)}


def validate_results(results, path):
    """The shape of results.json (its schema, verification/suites/README.md): raises
    ReportInputError naming the first field of the wrong type, so that no bad file ends in a
    traceback."""
    version = results.get("schema_version", SCHEMA_VERSION)
    if not isinstance(version, int) or version > SCHEMA_VERSION:
        raise ReportInputError(f"{path}: schema_version = {version!r}; this report reads "
                               f"versions up to {SCHEMA_VERSION}")
    if not isinstance(results["cases"], list):
        raise ReportInputError(f"{path}: 'cases' must be a list of records")
    if not isinstance(results["runs"], dict):
        raise ReportInputError(f"{path}: 'runs' must be an object of case -> run")
    for k, r in enumerate(results["cases"]):
        if not isinstance(r, dict):
            raise ReportInputError(f"{path}: cases[{k}] must be an object")
        for field, types in _RECORD_TYPES.items():
            if field in r and (not isinstance(r[field], types) or
                               (field != "pass" and isinstance(r[field], bool))):
                raise ReportInputError(
                    f"{path}: cases[{k}].{field} = {r[field]!r} must be "
                    + " or ".join("null" if t is type(None) else t.__name__ for t in types))


def load_timeseries(directory, case):
    """DIR/cases/<case>/timeseries.csv as {column: list of float}, or None if absent/empty."""
    path = os.path.join(directory, "cases", case, "timeseries.csv")
    if not os.path.isfile(path):
        return None
    columns = {}
    with open(path, encoding="utf-8", newline="") as f:
        reader = csv.reader(f)
        header = next(reader, None)
        if not header:
            return None
        header = [h.strip() for h in header]
        for name in header:
            columns[name] = []
        for row in reader:
            if len(row) != len(header):
                continue  # a truncated last line of a run that was stopped
            try:
                values = [float(x) for x in row]
            except ValueError:
                continue
            for name, v in zip(header, values):
                columns[name].append(v)
    if not columns.get("t"):
        return None
    return columns


def load_theory(directory, scene):
    """DIR/theory/<scene>.json (the PBM of that scene), or None."""
    return load_optional_json(os.path.join(directory, "theory", f"{scene}.json"))


def load_bench(directory):
    """DIR/bench: (benchmark files {file name: json}, peer.json, compare.json); None if absent."""
    bench_dir = os.path.join(directory, "bench")
    if not os.path.isdir(bench_dir):
        return None
    files = {}
    for path in sorted(glob.glob(os.path.join(bench_dir, "*.json"))):
        name = os.path.basename(path)
        if name in ("peer.json", "compare.json"):
            continue
        data = load_optional_json(path)
        if isinstance(data, dict) and "benchmarks" in data:
            files[name] = data
    peer = load_optional_json(os.path.join(bench_dir, "peer.json"))
    compare = load_optional_json(os.path.join(bench_dir, "compare.json"))
    if not files and peer is None and compare is None:
        return None
    return {"files": files, "peer": peer, "compare": compare}


# --- Records -----------------------------------------------------------------------------


def record_scene(record, runs):
    """The scene of a record's run (record.run.scene, else runs[case].scene)."""
    run = record.get("run") or runs.get(record.get("case"), {}) or {}
    return run.get("scene")


def record_velocity(record):
    """The inlet velocity a steady record belongs to: details.U, else u2 or u1 (m/s)."""
    details = record.get("details") or {}
    for key in ("U", "u2", "u1"):
        value = details.get(key)
        if isinstance(value, (int, float)):
            return float(value)
    return None


def _finite(value):
    return _is_number(value) and math.isfinite(value)


def recomputed_pass(record):
    """The verdict the report itself reaches from measured, theory and tolerance (it does not
    trust the stored `pass`): relative |m - t| / |t| <= tol, absolute |m - t| <= tol,
    upper-bound m < t; outcome (an extremes case): the outcome expected, its message holding
    the expected fragment, and a stable-accurate run within its relative check. A missing or
    non-finite number never passes."""
    ens = ensemble_of(record)
    if ens is not None:  # realisations: the interval of the mean deviation
        return ens["verdict"] == "pass"
    m, t, tol = record.get("measured"), record.get("theory"), record.get("tolerance")
    kind = record.get("error_kind", "relative")
    if kind == "outcome":  # an extremes case: the outcome, its message, and its check
        d = record.get("details") if isinstance(record.get("details"), dict) else {}
        outcome, message = d.get("outcome"), d.get("message") or ""
        if outcome != d.get("expected_outcome") or outcome == "unstable-undetected":
            return False
        if (d.get("expected_message") or "") not in message:
            return False
        if outcome != "stable-accurate":
            return True
        kind = "relative"
    if not (_finite(m) and _finite(t)):
        return False
    if kind == "upper-bound":
        return m < t
    if not _finite(tol):
        return False
    if kind == "relative":
        return t != 0 and abs(m - t) / abs(t) <= tol
    if kind == "absolute":
        return abs(m - t) <= tol
    return False


def stored_disagrees(record):
    """True when the stored verdict is not the boolean the report recomputes (a NaN measured
    stored as a pass, "pass": "no", a pass beyond its tolerance)."""
    return record.get("pass") is not recomputed_pass(record)


def outcome_label(record):
    """(css class, text) of a record's verdict against its expectation.

    The verdict is the report's own (recomputed_pass), never the stored one; where the two
    differ the text says so. The text always starts with 'pass' or 'fail' (what the run
    measured); the rest says how that compares with the expectation: an expected pass that
    fails is a regression, an expected fail that passes is an improvement.
    """
    passed = recomputed_pass(record)
    expected_pass = record.get("expected", "pass") == "pass"
    if record.get("quantity") == "run" and record.get("measured") is None:
        return "regression", "fail (case did not run)"
    ens = ensemble_of(record)
    if ens is not None:
        return _ensemble_label(record, ens)
    if stored_disagrees(record):
        return "regression", (f"{'pass' if passed else 'fail'} (the stored verdict "
                              f"{record.get('pass')!r} disagrees: recomputed from measured, "
                              "theory and tolerance)")
    if record.get("expected") == "info":
        return "info", f"{'pass' if passed else 'fail'} (informational: not scored)"
    lo_hi, m = record.get("expected_range"), record.get("measured")
    within = (isinstance(lo_hi, list) and len(lo_hi) == 2 and _is_number(m)
              and math.isfinite(m) and lo_hi[0] <= m <= lo_hi[1])
    if record.get("expected") == "scatter":
        # scatter-limited: its seeds straddle the tolerance; held to its expected_range
        verdict = "pass" if passed else "fail"
        if not within:
            return "regression", f"{verdict} (regression: off its scatter range {lo_hi})"
        range_text = f"[{lo_hi[0]:.4g}, {lo_hi[1]:.4g}]"
        if passed:
            return "pass", f"pass (scatter-limited, within {range_text})"
        return "expected-fail", f"fail (scatter-limited: within its seeds' range {range_text})"
    if passed and expected_pass:
        return "pass", "pass"
    if passed and not expected_pass:
        return "improvement", "pass (improvement: expected to fail)"
    if not passed and not expected_pass:  # a bounded expected failure
        if not within:
            return "regression", f"fail (regression: off its expected-fail range {lo_hi})"
        return "expected-fail", f"fail (expected, within [{lo_hi[0]:.4g}, {lo_hi[1]:.4g}])"
    return "regression", "fail (regression)"


def _ensemble_label(record, ens):
    """outcome_label of a record with realisations: the report's interval verdict against
    the stored one and the expectation."""
    verdict, n = ens["verdict"], ens["n"]
    stored = record.get("verdict")
    if stored is not None and stored != verdict and record.get("expected") != "info":
        return "regression", (f"{verdict} over {n} realisations (the stored verdict "
                              f"{stored!r} disagrees: recomputed from the realisations)")
    if record.get("expected") == "info":
        return "info", f"{verdict} over {n} realisations (informational: not scored)"
    lo_hi, m = record.get("expected_range"), ens.get("mean")
    within = (isinstance(lo_hi, list) and len(lo_hi) == 2 and _finite(m)
              and lo_hi[0] <= m <= lo_hi[1])
    expected = record.get("expected", "pass")
    if verdict == "undecided":
        need = (record.get("ensemble") or {}).get("n_to_decide")
        more = (f"about {need} would decide it" if isinstance(need, int) and need > 0
                else "its mean sits on the limit")
        if expected in ("scatter", "fail") and not within:
            return "regression", f"undecided over {n} realisations, mean off its range {lo_hi}"
        return "undecided", f"undecided over {n} realisations: needs more ({more})"
    if verdict == "pass":
        if expected == "fail":
            return "improvement", f"pass over {n} realisations (improvement: expected to fail)"
        return "pass", f"pass over {n} realisations"
    if expected == "pass":
        return "regression", f"fail over {n} realisations (regression)"
    if not within:
        return "regression", f"fail over {n} realisations (regression: mean off its range {lo_hi})"
    return "expected-fail", f"fail over {n} realisations (expected, within [{lo_hi[0]:.4g}, {lo_hi[1]:.4g}])"


def record_counts(results):
    """Counts of the records by the report's own verdicts (never the stored totals): passes
    as expected, expected failures, failures (regressions), improvements, stored verdicts
    that disagree, and the total."""
    records = results.get("cases", [])
    labels = [outcome_label(r)[0] for r in records]
    return {
        "passed": labels.count("pass"),
        "expected_failures": labels.count("expected-fail"),
        "regressions": labels.count("regression"),
        "improvements": labels.count("improvement"),
        "informational": labels.count("info"),
        "undecided": labels.count("undecided"),
        "disagreements": sum(1 for r in records if stored_disagrees(r)
                             and not (r.get("quantity") == "run" and r.get("measured") is None)),
        "total": len(records),
    }


# --- Speed-accuracy trade ----------------------------------------------------------------

ERROR_BUDGETS = (0.01, 0.02, 0.05, 0.10)  # budgets on the estimated error: 1, 2, 5, 10 %


def _is_number(value):
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def has_error_estimate(entry):
    """Whether a trade entry carries error_estimate (results written since it exists)."""
    return _is_number(entry.get("error_estimate"))


def trade_error(entry):
    """The error a trade run is ranked by: `error_estimate` (its estimated error against a run
    with every knob at its finest, non-negative) when it is a number, else |error_finest|
    (older results, which only compare runs of the same knob); None when neither is known."""
    if has_error_estimate(entry):
        return float(entry["error_estimate"])
    if _is_number(entry.get("error_finest")):
        return abs(float(entry["error_finest"]))
    return None


def trade_usable(entry):
    """A trade entry that ran and can be placed on the cost-error plane."""
    return (entry.get("outcome", "ok") != "refused" and entry.get("measured") is not None
            and _is_number(entry.get("wall_s")) and trade_error(entry) is not None)


def trade_bases(trade):
    """Base case names in order of first appearance."""
    bases = []
    for entry in trade:
        base = entry.get("base", "?")
        if base not in bases:
            bases.append(base)
    return bases


def trade_points(entries):
    """The runs of one base case on the cost-error plane, each counted once.

    The base run appears once per knob (same `case`); it becomes one point labelled "base",
    placed where its first usable entry is. Its error is the largest trade_error of its
    entries: with error_estimate they are all equal; with older results (|error_finest|, one
    per knob) the largest is the conservative choice. Returns dicts {case, knob, label,
    wall_s, error, error_pbm, is_base, estimated (error comes from error_estimate), entry},
    in the order of first appearance.
    """
    points, by_case = [], {}
    for e in entries:
        if not trade_usable(e):
            continue
        case = e.get("case")
        if e.get("is_base") and case in by_case:
            p = by_case[case]
            p["error"] = max(p["error"], trade_error(e))
            p["estimated"] = p["estimated"] and has_error_estimate(e)
            continue
        p = {"case": case, "knob": "base" if e.get("is_base") else e.get("knob"),
             "label": "base" if e.get("is_base") else entry_label(e),
             "wall_s": float(e["wall_s"]), "error": trade_error(e),
             "error_pbm": e.get("error_pbm") if _is_number(e.get("error_pbm")) else None,
             "is_base": bool(e.get("is_base")), "estimated": has_error_estimate(e), "entry": e}
        points.append(p)
        if e.get("is_base"):
            by_case[case] = p
    return points


def error_measure(points):
    """'estimate' when every point's error is an error_estimate, 'finest' when none is (older
    results), 'mixed' otherwise: which error the front and the budgets of a base refer to."""
    flags = {p["estimated"] for p in points}
    if flags == {True}:
        return "estimate"
    if flags == {False}:
        return "finest"
    return "mixed" if flags else "estimate"


def pareto_front(points):
    """Points (from trade_points) not dominated in (wall_s, error), sorted by wall_s.

    A run dominates another when it is no slower and no less accurate, and strictly better in
    one of the two. Ties (same cost and error) are all kept.
    """
    front = []
    for a in points:
        dominated = False
        for b in points:
            if b is a:
                continue
            if (b["wall_s"] <= a["wall_s"] and b["error"] <= a["error"]
                    and (b["wall_s"] < a["wall_s"] or b["error"] < a["error"])):
                dominated = True
                break
        if not dominated:
            front.append(a)
    front.sort(key=lambda p: (p["wall_s"], p["error"]))
    return front


def base_run(entries):
    """The base run of one base case's entries (is_base), preferring one that ran."""
    bases = [e for e in entries if e.get("is_base")]
    for e in bases:
        if trade_usable(e):
            return e
    return bases[0] if bases else None


def entry_label(entry):
    """knob=value, the label of a trade run."""
    return f"{entry.get('knob', '?')}={entry.get('value', '?')}"


def settings_text(settings):
    """The settings of a trade run on one line: 'dt=5e-06, E=1e+07, ...'."""
    if not settings:
        return "settings not recorded"
    parts = []
    for key, value in settings.items():
        if isinstance(value, list):
            value = "x".join(fmt_number(v) for v in value)
        elif isinstance(value, float):
            value = fmt_number(value)
        parts.append(f"{key}={value}")
    return ", ".join(parts)


# Advice for an error budget B needs the study to be converged at B: for every knob, the
# measured value of its finest run and of the next finest must differ by at most this fraction
# of B (otherwise the "error against the finest" is not an error estimate at B at all) [-].
CONVERGENCE_FRACTION = 0.5


# How a base run's own setting of a knob is read from its settings (the base run carries no
# value_num): the knob's cell count, particle count or number.
_BASE_SETTING = {
    "grid": lambda s: s["grid"][0] * s["grid"][1],
    "fluid_dim": lambda s: s["grid"][0],
    "width": lambda s: s["particles"],
}


def _setting_size(entry):
    """A number that orders a knob's settings: value_num, the cell count of an AxB grid, or for
    the base run its own setting; None for a choice between methods."""
    if _is_number(entry.get("value_num")):
        return float(entry["value_num"])
    value = str(entry.get("value", ""))
    if "x" in value:
        try:
            a, b = value.split("x")
            return float(a) * float(b)
        except ValueError:
            return None
    settings, knob = entry.get("settings") or {}, entry.get("knob")
    if entry.get("is_base") or value == "base":
        try:
            size = _BASE_SETTING[knob](settings) if knob in _BASE_SETTING else settings[knob]
        except (KeyError, TypeError, IndexError):
            return None
        return float(size) if _is_number(size) else None
    return None


def trade_convergence(entries):
    """Per knob of one base case: the relative change of the measured value between the knob's
    finest run (error_finest = 0) and the next finest (the nearest setting in log scale).
    [{knob, finest, next, change}], change None where the knob has no second usable run or its
    settings are not numbers (a choice of method, "categorical": not a refinement)."""
    out = []
    for knob in sorted({e.get("knob") for e in entries if e.get("knob")}):
        members = [e for e in entries if e.get("knob") == knob and trade_usable(e)
                   and _is_number(e.get("error_finest"))]
        finest = next((e for e in members if e.get("is_finest")
                       or e.get("case") == e.get("reference_case")
                       or e["error_finest"] == 0), None)
        others = [e for e in members if e is not finest]
        if finest is None or not others:
            out.append({"knob": knob, "finest": finest, "next": None, "change": None})
            continue
        sizes = [_setting_size(e) for e in [finest] + others]
        if not all(s is not None and s > 0 for s in sizes):
            # a choice between methods (voidage_method, fluid_dim as a label), not a
            # refinement: there is no next finer setting to converge towards
            out.append({"knob": knob, "finest": finest, "next": None, "change": None,
                        "categorical": True})
            continue
        nearest = min(others, key=lambda e: abs(math.log(_setting_size(e) / sizes[0])))
        out.append({"knob": knob, "finest": finest, "next": nearest,
                    "change": abs(nearest["error_finest"])})
    return out


def setting_label(entry):
    """A trade run's setting of its knob: its value, or for the base run its own setting."""
    value = entry.get("value")
    if value != "base":
        return str(value)
    settings, knob = entry.get("settings") or {}, entry.get("knob")
    if knob == "width" and "particles" in settings:
        return f"base, {settings['particles']} particles"
    if knob == "fluid_dim" and isinstance(settings.get("grid"), list):
        return f"base, {settings['grid'][0]} x {settings['grid'][1]} cells"
    setting = settings.get(knob)
    if isinstance(setting, list):
        return "x".join(str(v) for v in setting)
    return f"base, {setting}" if setting is not None else "base"


def converged_at(convergence, budget):
    """(converged, the knob entry that is not, or None) at an error budget."""
    worst = max((c for c in convergence if c["change"] is not None),
                key=lambda c: c["change"], default=None)
    if worst is None or worst["change"] <= CONVERGENCE_FRACTION * budget:
        return True, None
    return False, worst


def recommendations(points, base_entry, budgets=ERROR_BUDGETS):
    """For each error budget, the cheapest point (from trade_points) whose error is within it.

    Ties in wall time go to the smaller error. Returns a list of dicts {budget, point (or
    None), speedup (base wall_s / point wall_s, or None), base_point (the base run's point
    or None)}: data for the plain-language statement.
    """
    base_wall = base_entry.get("wall_s") if base_entry else None
    base_point = next((p for p in points if p["is_base"]), None)
    out = []
    for budget in budgets:
        within = [p for p in points if p["error"] <= budget]
        best = min(within, key=lambda p: (p["wall_s"], p["error"])) if within else None
        speedup = None
        if best is not None and _is_number(base_wall) and best["wall_s"] > 0:
            speedup = float(base_wall) / best["wall_s"]
        out.append({"budget": budget, "point": best, "speedup": speedup,
                    "base_point": base_point})
    return out


# --- Benchmarks --------------------------------------------------------------------------

DEFAULT_REGRESSION_THRESHOLD = 0.10  # a benchmark 10 % slower than its baseline is a regression


def bench_rows(files):
    """One row per benchmark run: file, name, kind, scene, threads, ns per particle-step...

    With repetitions, Google Benchmark writes iteration rows and aggregates; the median
    aggregate is used where it exists, otherwise the mean of the iteration rows.
    """
    rows = []
    for file_name, data in files.items():
        by_run = {}
        for b in data.get("benchmarks", []):
            run_name = b.get("run_name") or b.get("name", "?")
            by_run.setdefault(run_name, []).append(b)
        for run_name, items in by_run.items():
            medians = [b for b in items if b.get("run_type") == "aggregate"
                       and b.get("aggregate_name") == "median"]
            iterations = [b for b in items if b.get("run_type", "iteration") != "aggregate"]
            chosen = medians[:1] or iterations
            if not chosen:
                continue

            def mean_of(key):
                values = [float(b[key]) for b in chosen if isinstance(b.get(key), (int, float))]
                return sum(values) / len(values) if values else None

            parts = run_name.split("/")
            threads = chosen[0].get("threads")
            for p in parts:
                if p.startswith("threads:"):
                    threads = int(p.split(":", 1)[1])
            rows.append({
                "file": file_name,
                "name": run_name,
                "kind": parts[0],
                "scene": parts[1] if len(parts) > 1 else "",
                "threads": threads,
                "real_time": mean_of("real_time"),
                "time_unit": chosen[0].get("time_unit", ""),
                "ns_per_particle_step": mean_of("ns_per_particle_step"),
                "fluid_share": mean_of("fluid_share"),
                "particles": mean_of("particles"),
            })
    return rows


def coupling_ratios(rows):
    """Per scene: BM_coupled ns over BM_dem_only ns (the cost the CFD and coupling add)."""
    coupled = {r["scene"]: r for r in rows if r["kind"] == "BM_coupled"}
    dem_only = {r["scene"]: r for r in rows if r["kind"] == "BM_dem_only"}
    out = []
    for scene in coupled:
        c, d = coupled[scene], dem_only.get(scene)
        if d and c["ns_per_particle_step"] and d["ns_per_particle_step"]:
            ratio = c["ns_per_particle_step"] / d["ns_per_particle_step"]
            out.append({"scene": scene, "coupled": c["ns_per_particle_step"],
                        "dem_only": d["ns_per_particle_step"], "ratio": ratio,
                        "share": 1.0 - 1.0 / ratio, "fluid_share": c.get("fluid_share")})
    return out
