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
                     "expected_range": r.get("expected_range") if r else None,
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
        out = {"runs": [{"closure": r[0], "commit": r[1]} for r in runs], "records": table}
        if os.path.exists(a.json):  # the hand-written note and open list are kept
            with open(a.json, encoding="utf-8") as f:
                old = json.load(f)
            out.update({k: old[k] for k in ("note", "open") if k in old})
        with open(a.json, "w", encoding="utf-8") as f:
            json.dump(out, f, indent=1, sort_keys=True)
            f.write("\n")
    return 0


def unexplained(doc):
    """The failures of a closures.json document that carry no expectation: neither an expected
    failure or scatter range holding the measured value nor an entry of its `open` list (a
    failure without a tested cause, with what is known). [(closure, record, why)]."""
    open_items = {(o.get("closure"), o.get("record")) for o in doc.get("open", [])
                  if o.get("why")}
    out = []
    for closure, recs in doc.get("records", {}).items():
        for name, e in recs.items():
            if e.get("pass") is not False or e.get("expected") == "info":
                continue
            lo_hi, m = e.get("expected_range"), e.get("measured")
            held = (e.get("expected") in ("fail", "scatter") and isinstance(lo_hi, list)
                    and len(lo_hi) == 2 and _num(m) and lo_hi[0] <= m <= lo_hi[1])
            if not held and (closure, name) not in open_items:
                out.append((closure, name, f"fails (measured {m}) with expected "
                                           f"{e.get('expected')!r} and no open entry"))
    return out


if __name__ == "__main__":
    sys.exit(main())
