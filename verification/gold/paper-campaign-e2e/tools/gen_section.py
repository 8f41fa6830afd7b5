#!/usr/bin/python3
"""The gold README's section on the end-to-end run, from the run's case.json files and verify.log."""
import json, re, sys, os, datetime as dt
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from compare import pieces_records  # noqa: E402
run = sys.argv[1] if len(sys.argv) > 1 else '/work/campaign/run'
old = sys.argv[2] if len(sys.argv) > 2 else '/tmp/gold-before'
t0 = dt.datetime.fromisoformat(open('/work/campaign/started.txt').read().strip().replace('Z', '+00:00'))
log = open('/work/campaign/verify.log').read()
order = re.findall(r"\[verify\] finished (\S+) in ([0-9.]+) s", log)
suite_end = os.path.getmtime(os.path.join(run, 'results.json')) if os.path.exists(os.path.join(run, 'results.json')) else None
def fmt(v):
    return f"{v:.4g}" if isinstance(v, float) else str(v)
rows = []
tot = 0.0
for name, wall in order:
    cj = json.load(open(os.path.join(run, 'cases', name, 'case.json')))
    r = cj['run']; tot += float(wall)
    sp = r.get('shared_past')
    src = (f"the past of {sp.get('case', '?')}" if isinstance(sp, dict) else
           ('the cached bed' if r.get('packed_bed_from_cache') else 'its own packing'))
    o = pieces_records(old, name)
    same = sum(1 for x in cj['records'] if x['name'] in o and o[x['name']]['measured'] == x['measured'])
    moved = [abs(x['measured'] - o[x['name']]['measured']) / abs(o[x['name']]['measured'])
             for x in cj['records'] if x['name'] in o and o[x['name']]['measured'] not in (0, x['measured'])]
    verdicts = sum(1 for x in cj['records'] if x['name'] in o and (o[x['name']]['pass'], o[x['name']].get('expected')) != (x['pass'], x.get('expected')))
    cmp = f"{same} of {len(cj['records'])} to the bit" + (f"; the others by at most {100*max(moved):.2g} %" if moved else "") + (f"; **{verdicts} verdicts changed**" if verdicts else "")
    est = r.get('estimated_wall_s')
    rows.append(f"| {name} | {float(wall):.0f} | {'' if est is None else f'{est:.0f}'} | {src} | {cmp} |")
print("| case (in the order they finished) | wall [s] | estimate [s] | started from | records against the pieces' |")
print("|---|---|---|---|---|")
print("\n".join(rows))
print(f"\nsum of the case walls {tot:.0f} s ({tot/3600:.2f} h of one core)")
if suite_end:
    w = suite_end - t0.timestamp()
    print(f"suite wall (start to results.json) {w:.0f} s = {w/3600:.2f} h")
