#!/usr/bin/python3
"""Compare the finished cases of the end-to-end campaign run with the gold's records."""
import json, sys, pathlib
run = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else '/work/campaign/run')
gold = pathlib.Path('/work/main/verification/gold/paper-campaign')
for d in sorted((run / 'cases').iterdir()):
    cj = d / 'case.json'
    if not cj.exists():
        continue
    new = json.load(open(cj))
    old = json.load(open(gold / 'cases' / d.name / 'case.json'))
    oldr = {r['name']: r for r in old['records']}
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
