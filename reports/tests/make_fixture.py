#!/usr/bin/python3
"""Build reports/tests/fixture/: a trimmed real results folder plus SYNTHETIC trade, extremes
and bench folders (made-up but plausible numbers, for developing and testing the report).

    /usr/bin/python3 reports/tests/make_fixture.py --sample /path/to/verify-quick [--out DIR]

The real part (results.json, theory/, cases/*/timeseries.csv) is copied from --sample with the
time series thinned and fields.csv cut to its first rows. Without --sample only the synthetic
parts are (re)written. The synthetic parts are deterministic: no random numbers.
"""

import argparse
import json
import math
import os
import shutil

HERE = os.path.dirname(os.path.abspath(__file__))
SYNTHETIC_NOTE = ("SYNTHETIC FIXTURE: made-up numbers written by reports/tests/make_fixture.py "
                  "to exercise the report, not a measurement")
KEEP_FIELD_ROWS = 2  # fields.csv rows kept per case (the report does not plot fields)
RAIN_DOWN_THIN = 4  # keep every 4th timeseries row of the rain-down cases (not plotted)


def write_json(path, data):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w", encoding="utf-8") as f:
        json.dump(data, f, indent=1)
        f.write("\n")


def copy_sample(sample, out):
    """results.json and theory/ as they are; time series thinned; fields cut."""
    shutil.copy(os.path.join(sample, "results.json"), os.path.join(out, "results.json"))
    shutil.copytree(os.path.join(sample, "theory"), os.path.join(out, "theory"),
                    dirs_exist_ok=True)
    for case in sorted(os.listdir(os.path.join(sample, "cases"))):
        src = os.path.join(sample, "cases", case)
        dst = os.path.join(out, "cases", case)
        os.makedirs(dst, exist_ok=True)
        with open(os.path.join(src, "timeseries.csv"), encoding="utf-8") as f:
            lines = f.readlines()
        step = RAIN_DOWN_THIN if case.startswith("rain-down") else 1
        with open(os.path.join(dst, "timeseries.csv"), "w", encoding="utf-8") as f:
            f.writelines(lines[:1] + lines[1::step])
        fields = os.path.join(src, "fields.csv")
        if os.path.isfile(fields):
            with open(fields, encoding="utf-8") as f:
                rows = f.readlines()[:KEEP_FIELD_ROWS]
            with open(os.path.join(dst, "fields.csv"), "w", encoding="utf-8") as f:
                f.writelines(rows)


# --- Synthetic trade ---------------------------------------------------------------------

BASE_ERROR = 0.003  # made up: the base run sits 0.3 % off the converged value

# Per base case: quantity, unit, PBM value, the converged ("true") value, base settings,
# base wall time, and per knob the values (finest first) with their error model.
TRADE_BASES = {
    "water-step": {
        "quantity": "surface-speed-from-packed", "unit": "m/s", "theory": 6.233e-4,
        "converged": 6.21e-4, "wall": 58.6, "particles": 600,
        "settings": {"dt": 5e-6, "E": 1e7, "coupling_interval": 20, "grid": [1, 60],
                     "voidage_method": "exact", "mode": "coupled", "particles": 600},
        "knobs": {
            "dt": [2.5e-6, 5e-6, 1e-5, 2e-5],
            "E": [1e8, 1e7, 1e6],
            "coupling_interval": [5, 10, 20, 40, 80],
            "grid": [[1, 120], [1, 60], [1, 30]],
        },
    },
    "alumina-6": {
        "quantity": "steady-voidage", "unit": "-", "theory": 0.5087, "converged": 0.5052,
        "wall": 36.0, "particles": 1200,
        "settings": {"dt": 5e-7, "E": 1e8, "coupling_interval": 782, "grid": [10, 40],
                     "voidage_method": "exact", "mode": "coupled", "particles": 1200},
        "knobs": {
            "dt": [2.5e-7, 5e-7, 1e-6],
            "voidage_method": ["exact", "centroid"],
            "grid": [[20, 80], [10, 40], [5, 20]],
        },
    },
    "rain-down-5": {
        "quantity": "interface-speed-tracked", "unit": "m/s", "theory": 3.305e-2,
        "converged": 6.9e-3, "wall": 9.9, "particles": 300,
        "settings": {"dt": 5e-7, "E": 1e8, "coupling_interval": 747, "grid": [1, 30],
                     "voidage_method": "exact", "mode": "coupled", "particles": 300,
                     "fluid_dim": 1},
        "knobs": {
            "fluid_dim": [2, 1],
            "width": [2.8e-3, 1.4e-3, 7e-4],
        },
    },
}


def knob_factor(knob, value, base_value):
    """(cost factor vs the base, error fraction vs the converged value) of one knob setting.

    A made-up but plausible model: cost scales with 1/dt, sqrt(E) (the contact time step),
    grid cells and width; the error grows with dt, coarse grids, long coupling intervals.
    """
    if knob == "dt":
        r = value / base_value
        return 1.0 / r, 0.012 * r ** 1.5 - 0.003
    if knob == "E":
        r = value / base_value
        return math.sqrt(r) ** 0.5, 0.009 * math.log10(r)
    if knob == "coupling_interval":
        r = value / base_value
        return 0.55 + 0.45 / r, 0.018 * r - 0.006
    if knob == "grid":
        r = (value[0] * value[1]) / (base_value[0] * base_value[1])
        return 0.8 + 0.2 * r, -0.036 / math.sqrt(r) + 0.012
    if knob == "voidage_method":
        return (1.0, 0.0) if value == base_value else (0.7, 0.061)
    if knob == "fluid_dim":
        return (1.0, 0.0) if value == base_value else (3.2, -0.004)
    if knob == "width":
        r = value / base_value
        return r, 0.02 / r - 0.005
    raise ValueError(knob)


# Bases whose entries get no error_estimate, as results written before it existed: the
# report must fall back to |error_finest| for them.
NO_ESTIMATE_BASES = ("rain-down-5",)


def add_error_estimate(entries, knobs):
    """error_estimate of one base's entries: the run's error against a run with every knob at
    its finest, assuming the knobs' errors add. A run that turns knob K: |its error_finest|
    plus, over every other knob j, |error_finest| of the base run in j's sweep; the base run:
    that sum over all knobs. Null where an error_finest it needs is missing."""
    base_abs = {}  # knob -> |error_finest| of the base run in that knob's sweep
    for e in entries:
        if e["is_base"] and e.get("error_finest") is not None:
            base_abs[e["knob"]] = abs(e["error_finest"])
    for e in entries:
        if e.get("error_finest") is None:
            e["error_estimate"] = None
            continue
        others = knobs if e["is_base"] else [k for k in knobs if k != e["knob"]]
        if any(k not in base_abs for k in others):
            e["error_estimate"] = None
            continue
        own = 0.0 if e["is_base"] else abs(e["error_finest"])
        e["error_estimate"] = own + sum(base_abs[k] for k in others)


def value_text(value):
    if isinstance(value, list):
        return "x".join(str(v) for v in value)
    if isinstance(value, float):
        return f"{value:g}"
    return str(value)


def synthetic_trade():
    """The trade suite's results: records plus one `trade` entry per run (one refused)."""
    trade, records = [], []
    for base, spec in TRADE_BASES.items():
        for knob, values in spec["knobs"].items():
            base_value = spec["settings"][knob] if knob in spec["settings"] else values[-1]
            sweep = []
            _, err_at_base = knob_factor(knob, base_value, base_value)
            for value in values:
                cost, err = knob_factor(knob, value, base_value)
                # one base run for every knob: its error is the same in each sweep
                err = BASE_ERROR + err - err_at_base
                is_base = value == base_value
                case = f"{base}-base" if is_base else f"{base}-{knob}-{value_text(value)}"
                settings = dict(spec["settings"])
                settings[knob] = value
                measured = spec["converged"] * (1.0 + err)
                wall = round(spec["wall"] * cost, 3)
                entry = {
                    "case": case, "base": base, "knob": knob,
                    "value": "base" if is_base else value_text(value),  # as trade_table writes
                    "value_num": value if isinstance(value, (int, float)) else None,
                    "is_base": is_base, "quantity": spec["quantity"], "unit": spec["unit"],
                    "measured": measured, "theory": spec["theory"],
                    "error_pbm": (measured - spec["theory"]) / spec["theory"],
                    "wall_s": wall,
                    "particle_steps": round(spec["particles"] * wall * 1.1e7),
                    "settings": settings,
                }
                # water-step at dt = 2e-5 s is beyond the contact stability limit: refused
                if base == "water-step" and knob == "dt" and value == 2e-5:
                    entry.update({"outcome": "refused", "measured": None, "error_pbm": None,
                                  "error_finest": None, "wall_s": 0.4, "particle_steps": 0,
                                  "message": "dem.dt = 2e-05 s is above the stability limit "
                                             "1.1e-05 s of the settled bed (omega*dt = 3.5 > "
                                             "1.94); set dem.allow_unstable_dt = true to run"})
                sweep.append(entry)
            finest = sweep[0]
            for entry in sweep:
                entry["reference_case"] = finest["case"]
                entry["reference_value"] = finest["measured"]
                if entry["measured"] is not None:
                    entry["error_finest"] = ((entry["measured"] - finest["measured"])
                                             / finest["measured"])
            trade.extend(sweep)
        if base in NO_ESTIMATE_BASES:
            continue
        add_error_estimate([e for e in trade if e["base"] == base], list(spec["knobs"]))
    for e in trade:
        if e["measured"] is None:
            continue
        err = abs(e["error_pbm"])
        records.append({
            "name": f"{e['case']}/{e['quantity']}", "case": e["case"], "scenario": "trade",
            "quantity": e["quantity"], "unit": e["unit"], "measured": e["measured"],
            "theory": e["theory"], "paper": None, "error": err, "error_kind": "relative",
            "tolerance": 0.05, "tolerance_reason": "synthetic", "pass": err <= 0.05,
            "expected": "pass", "expected_reason": "", "wall_s": e["wall_s"], "details": {},
            "run": {}})
    return {"suite": "trade", "synthetic": True, "synthetic_note": SYNTHETIC_NOTE,
            "closure": "difelice", "commit": "synthetic", "cases": records, "runs": {},
            "trade": trade}


# --- Synthetic extremes ------------------------------------------------------------------


def synthetic_extremes():
    """One entry per outcome kind, and an unstable-undetected one (the report's banner)."""
    def entry(case, edge, setting, expected, outcome, message, check, wall):
        return {"case": case, "edge": edge, "setting": setting, "expected_outcome": expected,
                "outcome": outcome, "message": message, "check": check, "wall_s": wall}

    return {"suite": "extremes", "synthetic": True, "synthetic_note": SYNTHETIC_NOTE,
            "extremes": [
                entry("water-paper-dt", "the paper's dt with the paper's E (1e8 Pa)",
                      "dem.dt=1e-5 particles.E=1e8", "refused", "refused",
                      "dem.dt = 1e-05 s is above the stability limit 3.1e-06 s of the settled "
                      "bed", None, 0.6),
                entry("water-soft-contacts", "contacts 10x softer than the paper",
                      "particles.E=1e6 dem.dt=1e-5", "stable-accurate", "stable-accurate",
                      "steady voidage within tolerance",
                      {"quantity": "steady-voidage", "measured": 0.6841, "reference": 0.6907,
                       "error": -0.0096, "tolerance": 0.02}, 31.2),
                entry("air-long-coupling", "coupling interval 20x the default",
                      "coupling.interval=15000", "stopped", "stopped",
                      "voidage fell below eps_floor = 0.3 in cell (4, 2) at t = 0.0135 s: the "
                      "coupling interval is too long", None, 4.1),
                entry("air-elutriation", "inlet above the terminal velocity",
                      "inlet.velocities=0.2", "stopped", "stopped",
                      "every particle left through the top at t = 0.041 s", None, 2.7),
                entry("air-tiny-cells", "cells smaller than a particle",
                      "fluid.nx=100 fluid.ny=400", "refused", "refused",
                      "fluid cell 15 um is smaller than the particle diameter 70 um", None, 0.3),
                entry("air-near-umf", "inlet 3 % above u_mf", "inlet.velocities=4.0e-3",
                      "stable-accurate", "stable-accurate", "steady voidage within tolerance",
                      {"quantity": "steady-voidage", "measured": 0.4651, "reference": 0.4689,
                       "error": -0.0081, "tolerance": 0.02}, 33.8),
                entry("air-no-floor", "voidage floor switched off on a fine grid",
                      "fluid.eps_floor=0 fluid.nx=40 fluid.ny=160", "stopped",
                      "unstable-undetected",
                      "no error raised; the accuracy check found steady voidage 0.312 against "
                      "0.4858 (-36 %)",
                      {"quantity": "steady-voidage", "measured": 0.312, "reference": 0.4858,
                       "error": -0.358, "tolerance": 0.02}, 40.5),
            ]}


# --- Synthetic benchmarks ----------------------------------------------------------------


def bench(name, ns, particles, extra=None, unit="ms"):
    """One Google Benchmark entry; real_time is per iteration (one step or interval)."""
    per_iteration_ms = ns * particles * 1e-6
    b = {"name": name, "family_index": 0, "per_family_instance_index": 0, "run_name": name,
         "run_type": "iteration", "repetitions": 1, "repetition_index": 0, "threads": 1,
         "iterations": 1000, "real_time": per_iteration_ms, "cpu_time": per_iteration_ms,
         "time_unit": unit, "ns_per_particle_step": ns, "particles": particles}
    b.update(extra or {})
    return b


def synthetic_bench(out):
    context = {"date": "2025-01-01T00:00:00+00:00", "host_name": "synthetic", "num_cpus": 2,
               "mhz_per_cpu": 2400, "library_build_type": "release", "synthetic": True,
               "note": SYNTHETIC_NOTE}
    dem = [bench("BM_dem_step/water-glass/threads:1/min_time:2.000/real_time", 95.0, 15000),
           bench("BM_dem_step/water-glass/threads:2/min_time:2.000/real_time", 56.0, 15000),
           bench("BM_dem_step/alumina-air/threads:1/min_time:2.000/real_time", 88.0, 10000),
           bench("BM_dem_step/alumina-air/threads:2/min_time:2.000/real_time", 52.0, 10000)]
    coupled = [bench("BM_coupled/water-glass", 109.0, 15000,
                     {"coupling_interval": 33, "fluid_share": 0.11}),
               bench("BM_dem_only/water-glass", 95.5, 15000),
               bench("BM_coupled/alumina-air", 101.0, 10000,
                     {"coupling_interval": 782, "fluid_share": 0.07}),
               bench("BM_dem_only/alumina-air", 93.0, 10000)]
    write_json(os.path.join(out, "bench", "bm_dem_step.json"),
               {"context": context, "benchmarks": dem})
    write_json(os.path.join(out, "bench", "bm_coupled.json"),
               {"context": context, "benchmarks": coupled})
    write_json(os.path.join(out, "bench", "peer.json"),
               {"peer": "LAMMPS", "scene": "water-glass", "dt": 3e-6, "steps": 2000,
                "ours_ns_per_particle_step": 95.0, "peer_ns_per_particle_step": 152.0,
                "ratio_peer_over_ours": 152.0 / 95.0, "synthetic": True})
    rows = [{"name": b["name"], "baseline": base, "current": b["ns_per_particle_step"],
             "change": (b["ns_per_particle_step"] - base) / base}
            for b, base in zip(dem + coupled, (97.0, 55.0, 76.0, 51.5, 108.0, 96.0, 100.0, 92.0))]
    write_json(os.path.join(out, "bench", "compare.json"),
               {"baseline": "synthetic-baseline", "threshold": 0.10, "synthetic": True,
                "regressions": [r for r in rows if r["change"] > 0.10], "rows": rows})


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--sample", help="a real `fluidbed verify --suite quick` folder")
    parser.add_argument("--out", default=os.path.join(HERE, "fixture"))
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    if args.sample:
        copy_sample(args.sample, args.out)
    write_json(os.path.join(args.out, "trade", "results.json"), synthetic_trade())
    write_json(os.path.join(args.out, "extremes", "results.json"), synthetic_extremes())
    synthetic_bench(args.out)
    print(f"fixture written to {args.out}")


if __name__ == "__main__":
    main()
