#!/usr/bin/python3
"""summarise.py DIR...: per run folder of probe.sh, dp/W over the last 40 % and the largest
kinetic energy there (a bed at rest: below 1e-18 J; a vibrating one: 1e-14 to 1e-11 J)."""
import csv
import json
import sys

for d in sys.argv[1:]:
    rows = list(csv.DictReader(open(f"{d}/timeseries.csv")))
    end = float(rows[-1]["t"])
    late = [r for r in rows if float(r["t"]) >= 0.6 * end]
    dpw = sum(float(r["pressure_drop"]) / float(r["bed_weight_per_area"]) for r in late) / len(late)
    ke = max(float(r["kinetic_energy"]) for r in late)
    s = json.load(open(f"{d}/summary.json"))
    print(f"{d}: interval {s['coupling_interval_min']}-{s['coupling_interval_max']}, "
          f"dp/W {dpw:.3f}, max kinetic energy {ke:.2e} J")
