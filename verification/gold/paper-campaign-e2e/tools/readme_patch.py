#!/usr/bin/python3
"""Put the end-to-end run's section at the top of the gold README (after integrate.sh)."""
import json, subprocess, sys
p = '/work/main/verification/gold/paper-campaign/README.md'
s = open(p).read()
table = subprocess.run(['/work/campaign/gen_section.py'], capture_output=True, text=True).stdout
wall = sys.argv[1]  # e.g. "10350 s (2.88 h)"
end = sys.argv[2]   # e.g. "14:26:05"
runs = json.load(open('/work/campaign/run/results.json'))['runs'].values()
ratios = [r['estimated_wall_s'] / r['wall_s'] for r in runs if r.get('estimated_wall_s')]
head_old = s[:s.index("- `results.json`")]
head_new = f"""# The paper campaign (issue 14): all 21 cases, run end to end

`fluidbed verify --suite paper` runs the paper's Tables 1-2 at their own scale. This folder holds
one run of every case of `verify --suite paper --list`: `fluidbed verify --suite paper --jobs 2`
with the binary of 760ef2a, 2026-12-22 from 11:33:35 to {end} UTC on the 2-core AMD EPYC VM
(AVX-512), **{wall} of wall for the whole campaign** (the end-to-end run, below):
"""
s = s.replace(head_old, head_new, 1)
marker = s.index("| case | binary |")
section = f"""## The end-to-end run (2026-12-22)

{table}
- The cases ran two at a time, in the suite's order; the water beds after the first two and every
  air bed after the first came from the run's packing cache, and the step to 1.5 mm/s and the
  rain-downs at 1.3-1.75 u_mf started from the past another case left (the suites' shared work).
- Beside the run for 18 minutes (11:36-11:54 UTC), issue 13's quick probes ran one at a time (for 4
  of those minutes two at a time): paper-water-0.9 and -1.2 took 2098 and 2139 s, where their rate
  alone, 0.0117 simulated s per wall s over the last minutes of 0.9 mm/s, gives about 1410 s. The
  campaign lost about 11 minutes of wall to them.
- Every water and rain-down record equals the pieces' (below) to the last bit: their binaries
  (eb1da1d, 400290b, c01fc35, 4fb530b) give 760ef2a's bits. The air records moved by at most
  0.2 % (the voidage weights and pressure solver of ce9e1e7 came after the air pieces, 4f3ac3c
  and d086122); no verdict changed.
- The estimates (`scene_costs` in suites.cpp: 43 ns per particle-step for the water bed, 34.5 for
  the air bed, from older binaries) run {min(ratios):.2f}-{max(ratios):.2f} times the measured walls.

The table and sections below describe the pieces this run replaced (the binaries, dates and
walls of their first runs) and the probes that test the findings; their numbers are the pieces',
equal to this run's for water and the rain-downs and within 0.2 % for air.

## The pieces (2026-12-16 to 2026-12-22)

"""
s = s[:marker] + section + s[marker:]
open(p, 'w').write(s)
print("patched")
