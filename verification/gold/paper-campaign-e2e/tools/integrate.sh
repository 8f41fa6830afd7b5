#!/bin/bash
# Replace the paper gold's records by the end-to-end run's (run after the run has finished).
set -e
RUN=${1:-/work/campaign/run}; G=/work/main/verification/gold/paper-campaign; FB=/work/main/build/verification/fluidbed
[ $(ls $RUN/cases/*/case.json | wc -l) = 21 ] || { echo "not all 21 cases finished"; exit 1; }
rm -rf /tmp/gold-before && cp -r $G /tmp/gold-before
for d in $RUN/cases/*/; do c=$(basename $d); rm -f $G/cases/$c/*; mkdir -p $G/cases/$c
  for f in case.json timeseries.csv log.txt plug.csv; do [ -f $d/$f ] && cp $d/$f $G/cases/$c/; done; done
# results.json and theory/ as the rescore of the stored cases writes them (the gold test's procedure)
rm -rf /tmp/goldcopy && cp -r $G /tmp/goldcopy
$FB verify --suite paper --rescore --out /tmp/goldcopy --only $(ls $G/cases) > /tmp/goldcopy.log 2>&1 || true
tail -3 /tmp/goldcopy.log
cp /tmp/goldcopy/results.json $G/results.json; rm -rf $G/theory; cp -r /tmp/goldcopy/theory $G/theory
/usr/bin/python3 $G/field_analysis.py $G/field_analysis.json $(for c in paper-air-4.5 paper-air-5 paper-air-5.5 paper-air-6 paper-air-6.5 paper-air-7 paper-air-9 paper-air-12 paper-water-0.9 paper-water-1.2 paper-water-4 paper-water-1.5; do echo $RUN/cases/$c; done)
$FB report --help > /dev/null
echo "now: fluidbed report on the gold (see its README), ctest -R paper-gold, compare.py, the README"
