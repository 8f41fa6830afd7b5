#!/bin/bash
# Copy the end-to-end campaign's finished cases (small files only) into the repository's staging
# folder and commit them: a fresh machine can resume from what is committed.
set -e
R=/work/campaign/run/cases; S=/work/main/verification/gold/paper-campaign-e2e
mkdir -p $S/cases
n=0
for d in $R/*/; do c=$(basename $d); [ -f $d/case.json ] || continue; [ -f $S/cases/$c/case.json ] && continue
  mkdir -p $S/cases/$c; for f in case.json timeseries.csv log.txt plug.csv; do [ -f $d/$f ] && cp $d/$f $S/cases/$c/; done; n=$((n+1)); done
cd /work/main && git add $S && { git diff --cached --quiet || git commit -q -m "paper-campaign-e2e: the end-to-end paper campaign of 2026-12-22 (760ef2a's binary, --jobs 2), $(ls $S/cases | wc -l) of 21 cases finished: $(ls $S/cases | tr '\n' ' ')"; }
echo "staged $n new"
