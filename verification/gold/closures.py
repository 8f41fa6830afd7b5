#!/usr/bin/env python3
"""Every registered drag closure through one suite, each scored against the PBM built on that
same closure: runs of `fluidbed verify --suite quick --closure NAME`.

    closures.py RESULTS_DIR [RESULTS_DIR ...] [--seeds quick-seeds.json] [--json FILE]

For every record and closure it prints the error over the record's tolerance (a number above 1
fails) and, per closure, the records that fail. With --seeds (scatter.py's measurement of the
default closure's realisations) a failure is marked `~` where the default closure's own seeds
reach the same error over tolerance: a failure of that size is within the realisation scatter,
not evidence against the closure. Exit 0 always: a measurement, not a check (issue 13: the
closures' expectations are to be set from it).
"""
import argparse
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from gold import load_results, _num  # noqa: E402
from scatter import error_of  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dirs", nargs="+")
    ap.add_argument("--seeds", help="scatter.py --json output for the default closure")
    ap.add_argument("--json")
    a = ap.parse_args(argv)
    seed_worst = {}
    if a.seeds:
        with open(a.seeds, encoding="utf-8") as f:
            for e in json.load(f)["records"]:
                xs = [x for x in e.get("error_over_tolerance", []) if _num(x)]
                if xs:
                    seed_worst[e["record"]] = max(xs)
    runs = []
    for d in a.dirs:
        res = load_results(d)
        closure = res.get("closure")
        if not isinstance(closure, str) or closure == "scene default":
            closure = "scene default"
        runs.append((closure, res.get("commit"), {c["name"]: c for c in res.get("cases", [])}))
    names = sorted(set().union(*(set(r[2]) for r in runs)))
    table = {}
    print(f"{'record':46s} " + " ".join(f"{r[0][:9]:>9s}" for r in runs))
    for n in names:
        cells = []
        for closure, _, recs in runs:
            r = recs.get(n)
            e = error_of(r, r.get("measured")) if r else None
            ratio = e[0] / e[1] if e and e[1] else None
            within = ratio is not None and ratio > 1 and ratio <= seed_worst.get(n, 0.0)
            entry = {"measured": r.get("measured") if r else None,
                     "theory": r.get("theory") if r else None,
                     "pass": r.get("pass") if r else None,
                     "expected": r.get("expected") if r else None,
                     "error_over_tolerance": ratio,
                     "within_seed_scatter": within}
            table.setdefault(closure, {})[n] = entry
            if r is None:
                cells.append(f"{'absent':>9s}")
            elif ratio is None:
                cells.append(f"{('pass' if r.get('pass') else 'FAIL'):>9s}")
            else:
                cells.append(f"{ratio:8.2f}{'~' if within else ('!' if ratio > 1 else ' ')}")
        print(f"{n:46s} " + " ".join(cells))
    print("(error over tolerance; ! fails, ~ fails within the default closure's seed scatter)")
    for closure, _, recs in runs:
        fails = [n for n, e in table[closure].items() if e["pass"] is False]
        beyond = [n for n in fails if not table[closure][n]["within_seed_scatter"]]
        print(f"{closure}: {len(recs)} records, {len(fails)} fail, {len(beyond)} of them beyond "
              f"the seed scatter: {', '.join(beyond) or '-'}")
    if a.json:
        with open(a.json, "w", encoding="utf-8") as f:
            json.dump({"runs": [{"closure": r[0], "commit": r[1]} for r in runs],
                       "records": table}, f, indent=1, sort_keys=True)
            f.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
