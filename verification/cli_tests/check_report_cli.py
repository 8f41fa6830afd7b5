#!/usr/bin/env python3
"""`fluidbed report DIR` end to end: on a copy of the report fixture (reports/tests/fixture) it
must exit 0 and write DIR/report.html with the five figures of the paper; on a folder without
results.json it must exit non-zero and name results.json (issue 6: "`fluidbed report DIR`
writes it into DIR"). Usage: check_report_cli.py FLUIDBED FIXTURE WORK"""
import os
import shutil
import subprocess
import sys


def main():
    exe, fixture, work = sys.argv[1:4]
    shutil.rmtree(work, ignore_errors=True)
    target = os.path.join(work, "results")
    shutil.copytree(fixture, target)
    problems = []
    r = subprocess.run([exe, "report", target], capture_output=True, text=True)
    if r.returncode != 0:
        problems.append(f"fluidbed report exited {r.returncode}: {r.stderr[-400:]}")
    html = os.path.join(target, "report.html")
    if not os.path.isfile(html) or os.path.getsize(html) == 0:
        problems.append("no report.html written into DIR")
    for n in range(1, 6):
        png = os.path.join(target, "report-figures", f"fig{n}.png")
        if not os.path.isfile(png):
            problems.append(f"missing {png}")
    empty = os.path.join(work, "empty")
    os.makedirs(empty)
    r = subprocess.run([exe, "report", empty], capture_output=True, text=True)
    if r.returncode == 0 or "results.json" not in r.stderr:
        problems.append(f"an empty folder gave exit {r.returncode}, stderr {r.stderr!r}")
    for p in problems:
        print("PROBLEM:", p)
    print("fluidbed report:", "ok" if not problems else f"{len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
