#!/usr/bin/python3
"""Compare the finished cases of the end-to-end campaign run with the gold's records."""
import json, sys, pathlib

GOLD = pathlib.Path('/work/main/verification/gold/paper-campaign')


def pieces_records(gold, case):
    """The gold's records of one case, from its results.json (the verdicts as rescored)."""
    cases = json.load(open(pathlib.Path(gold) / 'results.json'))['cases']
    return {r['name']: r for r in cases if r['name'].startswith(case + '/')}


def main(run):
    for d in sorted((pathlib.Path(run) / 'cases').iterdir()):
        cj = d / 'case.json'
        if not cj.exists():
            continue
        new = json.load(open(cj))
        old = json.load(open(GOLD / 'cases' / d.name / 'case.json'))
        oldr = pieces_records(GOLD, d.name)
        w = new['run'].get('wall_s'); e = new['run'].get('estimated_wall_s')
        print(f"{d.name}: wall {w:.0f} s (estimate {e if e is None else round(e)}), gold wall {old['run'].get('wall_s', 0):.0f} s")
        for r in new['records']:
            o = oldr.get(r['name'])
            m = r['measured']
            if o is None:
                print(f"   {r['name']}: new record {m}")
                continue
            om = o['measured']
            same = m == om
            rel = '' if same or not om else f" rel {(m - om) / abs(om):+.2e}"
            print(f"   {r['name']:45s} {'bitwise' if same else 'DIFFERS'} {m!r} (gold {om!r}){rel} pass {r['pass']} exp {r.get('expected')}")


if __name__ == '__main__':
    main(sys.argv[1] if len(sys.argv) > 1 else '/work/campaign/run')
