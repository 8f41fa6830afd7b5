#!/usr/bin/env python3
"""Collect the quick rain-down fits of the drag probe into summary.json.

    summarise.py OUT_DIR...     each OUT_DIR a `fluidbed verify --suite quick --only rain-down-1.15
                                rain-down-1.3 rain-down-1.45 rain-down-1.6 [--closure C]
                                --set material.mu=MU particles.seed=S` folder; prints the table,
                                writes summary.json

Di Felice's seeds 1-3 at the nominal viscosity are read from ../../quick-seeds.json (the quick
suite's own seed record), not rerun.
"""
import json
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
MU_NOMINAL = 1.8e-5  # Table 2 (spec README erratum 1)


def override(run, key):
    for o in run.get("overrides", []):
        if o.startswith(key + "="):
            return o.split("=", 1)[1]
    return None


def one(folder):
    res = json.load(open(os.path.join(folder, "results.json"), encoding="utf-8"))
    by = {c["name"]: c for c in res["cases"]}
    fit = by["rain-down-fit/u_D-intercept-paper-method"]
    tracked = by["rain-down-fit/u_D-intercept-tracked"]
    first = by["rain-down-1.15/interface-speed-paper"]
    speeds = [by[f"rain-down-{f}/interface-speed-paper"]["details"] for f in ("1.15", "1.3", "1.45", "1.6")]
    closure = res.get("closure")
    return {
        "closure": "difelice" if closure in (None, "scene default") else closure,
        "mu": float(override(first["run"], "material.mu") or MU_NOMINAL),
        "seed": int(override(first["run"], "particles.seed") or 1),
        "commit": first["run"].get("commit"),
        "u_mf_plug": [s["u_mf_plug"] for s in speeds],
        "speed": [s["speed"] for s in speeds],
        "intercept_paper_method": fit["measured"],
        "fit_r2": fit["details"]["r2"],
        "intercept_tracked_over_u_D": tracked["measured"],
        "u_D_eq8": fit["details"]["u_D_eq8"],
    }


def nominal():
    seeds = json.load(open(os.path.join(HERE, "..", "..", "quick-seeds.json"), encoding="utf-8"))
    rec = {r["record"]: r for r in seeds["records"]}
    pm = rec["rain-down-fit/u_D-intercept-paper-method"]
    tr = rec["rain-down-fit/u_D-intercept-tracked"]
    return [{"closure": "difelice", "mu": MU_NOMINAL, "seed": int(s), "source": "quick-seeds.json",
             "intercept_paper_method": m, "intercept_tracked_over_u_D": t}
            for s, m, t in zip(pm["seeds"], pm["measured"], tr["measured"])]


def main(argv):
    rows = nominal() + [one(f) for f in argv]
    rows.sort(key=lambda r: (r["closure"], r["mu"], r["seed"]))
    print(f"{'closure':>9} {'mu [Pa s]':>10} {'seed':>4} {'u_D-intercept (paper method) [mm/s]':>36} "
          f"{'tracked / u_D':>14}")
    for r in rows:
        print(f"{r['closure']:>9} {r['mu']:10.4g} {r['seed']:4d} {1e3 * r['intercept_paper_method']:36.2f} "
              f"{r['intercept_tracked_over_u_D']:14.3f}")
    with open(os.path.join(HERE, "summary.json"), "w", encoding="utf-8") as f:
        json.dump({"note": "quick rain-down fits: Di Felice at six viscosities, Beetstra and Rong at "
                           "Table 2's and at the one that gives Di Felice's u_mf; see README.md",
                   "runs": rows}, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main(sys.argv[1:])
