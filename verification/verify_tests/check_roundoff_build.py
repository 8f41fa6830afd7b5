#!/usr/bin/env python3
"""A build that changes only round-off is another realisation, not a regression (issue 39).

Configures and builds `fluidbed` in BUILD_DIR with fused multiply-adds (-mfma
-ffp-contract=fast: every a*b+c the compiler may fuse is rounded once instead of twice), runs
the quick suite with it through check_quick_suite.py (the pass flags against the gold
ensemble's one_seed, every value within its prediction interval) and requires that no record
is flagged, while the run differs from the default build's: at least one measured value off
the gold's seed-1 realisation (else the build changed nothing and the check would be empty).
Long (about 10 minutes on 2 cores): CTest label `long`, not in the test command.
Usage: check_roundoff_build.py SOURCE_DIR BUILD_DIR
"""
import json
import os
import subprocess
import sys

FLAGS = "-mfma -ffp-contract=fast"


def main():
    src, build = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    os.makedirs(build, exist_ok=True)
    cfg = ["cmake", "-S", src, "-B", build, "-DCMAKE_BUILD_TYPE=Release",
           f"-DCMAKE_CXX_FLAGS={FLAGS}"]
    if subprocess.call(cfg) != 0:
        return print("configure failed") or 1
    if subprocess.call(["cmake", "--build", build, "-j", str(os.cpu_count() or 2),
                        "--target", "fluidbed"]) != 0:
        return print("build failed") or 1
    exe = os.path.join(build, "verification", "fluidbed")
    out = os.path.join(build, "verify-quick-roundoff")
    check = os.path.join(src, "verification", "verify_tests", "check_quick_suite.py")
    rc = subprocess.call([sys.executable, check, exe, out])
    with open(os.path.join(src, "verification", "gold", "quick.json"), encoding="utf-8") as f:
        g = json.load(f)
    with open(os.path.join(out, "results.json"), encoding="utf-8") as f:
        res = json.load(f)
    moved = 0
    for r in res["cases"]:
        rec = g["records"].get(r["name"], {})
        seeds, values = rec.get("seeds") or [], rec.get("values") or []
        if 1 in seeds and isinstance(r.get("measured"), (int, float)):
            ref = values[seeds.index(1)]
            moved += isinstance(ref, (int, float)) and r["measured"] != ref
    print(f"{moved} of {len(res['cases'])} records differ from the default build's seed 1")
    if moved == 0:
        print("PROBLEM: the round-off build gave the default build's bits: no new realisation")
        return 1
    return rc


if __name__ == "__main__":
    sys.exit(main())
