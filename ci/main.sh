#!/usr/bin/env bash
# The main job: set-up (packages, configure, build), then the quick validation campaign and its
# report, all in OUT (default out/main):
#   OUT/results.json, OUT/cases/   the quick DEM-CFD suite scored against the PBM (~4.5 min)
#   OUT/theory/                    the PBM of each scene on its closure (written by verify)
#   OUT/theory-<preset>-<closure>.json   the PBM for every registered closure
#   OUT/extremes/                  the stability-at-the-extremes matrix (~0.5 min)
#   OUT/trade/                     the speed-accuracy trade study, 44 runs (~12 min on 2 cores)
#   OUT/bench/                     Google Benchmark JSON and the LAMMPS peer (ci/bench.sh --quick)
#   OUT/report.html, OUT/report-figures/   the validation report (fluidbed report OUT)
# FLUIDBED_MAIN_SKIP="trade bench" leaves those parts out (their report sections say so).
# A paper campaign folder gets the same report: fluidbed report out/verify-paper.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${FLUIDBED_BUILD:-$here/build}"
out="${1:-$here/out/main}"
skip=" ${FLUIDBED_MAIN_SKIP:-} "
"$here/ci/setup.sh" "$build"
fluidbed="$build/verification/fluidbed"
mkdir -p "$out"
for preset in water-glass alumina-air; do
  "$fluidbed" theory --preset "$preset"
  for closure in $("$fluidbed" theory --list-closures | awk 'NR > 1 && !/^ / {print $1}'); do
    "$fluidbed" theory --preset "$preset" --closure "$closure" --json > "$out/theory-$preset-$closure.json"
  done
done
# Exit status 1 (a record off its expected outcome) still yields a report that shows it.
status=0
"$fluidbed" verify --suite quick --out "$out" || status=$?
"$fluidbed" verify --suite extremes --out "$out/extremes" || status=$?
[[ $skip == *" trade "* ]] || "$fluidbed" verify --suite trade --out "$out/trade" || status=$?
[[ $skip == *" bench "* ]] || "$here/ci/bench.sh" "$out/bench" --quick || status=$?
"$fluidbed" report "$out"
echo "[main] results and report in $out (report.html); exit status $status"
exit "$status"
