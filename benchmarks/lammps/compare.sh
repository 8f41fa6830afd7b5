#!/usr/bin/env bash
# Runs our DEM step and LAMMPS on the same settled bed, one core each, and prints the ratio
# LAMMPS ns/particle-step over ours. Usage: compare.sh [build-dir] [preset] [steps] [dt]
# (dt default: the largest stable one the benchmark uses, from the Gershgorin bound).
set -euo pipefail
build=${1:-build-dem}; preset=${2:-water-glass}; steps=${3:-1000}
here=$(cd "$(dirname "$0")" && pwd)
out=$(mktemp -d)
ckpt="$build/dem-cache/$preset.ckpt"
from=(); [[ -f $ckpt ]] && from=(--from "$ckpt")
# The bed's material, box and contacts from its scene file (the one definition of the system).
read -r d rho W H E nu e mu dtdef < <("$build/verification/fluidbed" scene --print "$preset" | \
  /usr/bin/python3 -c '
import sys, tomllib
s = tomllib.loads(sys.stdin.read())
m, b, p, k = s["material"], s["box"], s["particles"], s["dem"]
# the benchmark dt: Table 2 dt for air; for water the largest stable one bm_dem_step uses
dt = 2.2e-6 if s["scene"]["name"] == "water-glass" else k["dt"]
print(m["d"], m["rho_p"], b["width"], b["height"], p["E"], p["nu"], k["restitution_pp"],
      k["friction_pp"], dt)')
dt=${4:-$dtdef}
ours=$(OMP_NUM_THREADS=1 "$build/verification/fluidbed" dem --preset "$preset" "${from[@]}" \
       --dt "$dt" --bench-steps "$steps" --out "$out" --json | python3 -c \
       'import json,sys; print(json.load(sys.stdin)["ns_per_particle_step"])')
mass=$(python3 -c "import math; print($rho*math.pi/6*$d**3)")
skin=$(python3 -c "print(0.2*$d)")
(cd "$out" && OMP_NUM_THREADS=1 lmp -in "$here/in.settled_bed" -log lammps.log -screen none \
   -var data bed.data -var mass "$mass" -var E "$E" -var nu "$nu" -var e "$e" -var mu "$mu" \
   -var dt "$dt" -var steps "$steps" -var W "$W" -var H "$H" -var skin "$skin")
lmp_ns=$(python3 - "$out/lammps.log" <<'PY'
import re, sys
m = re.search(r"Loop time of ([0-9.eE+-]+) on 1 procs for (\d+) steps with (\d+) atoms", open(sys.argv[1]).read())
t, n, a = float(m.group(1)), int(m.group(2)), int(m.group(3))
print(t / (n * a) * 1e9)
PY
)
python3 -c "print(f'$preset dt=$dt steps=$steps: ours {float(\"$ours\"):.1f} ns/particle-step, LAMMPS {float(\"$lmp_ns\"):.1f} ns/particle-step, ratio LAMMPS/ours = {float(\"$lmp_ns\")/float(\"$ours\"):.2f}')"
rm -rf "$out"
