#!/usr/bin/env python3
"""`fluidbed verify` refuses bad options before any case starts.

Reference: the project's input rules (README): an unknown key or value is an error naming it,
the value and the allowed range, before anything runs. Each case below is one rule; each must
exit non-zero within seconds, name what is wrong, and start no case (no cases/<case>/log.txt).
Usage: check_verify_errors.py FLUIDBED WORKDIR
"""
import json
import os
import shutil
import subprocess
import sys


def main():
    exe, work = sys.argv[1], sys.argv[2]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    problems = []

    def expect_error(name, args, *needles, env=None):
        out = os.path.join(work, name)
        r = subprocess.run([exe, "verify", *args, "--out", out], capture_output=True, text=True,
                           timeout=60, env=env)
        started = os.path.isdir(os.path.join(out, "cases")) and any(
            os.path.exists(os.path.join(out, "cases", c, "log.txt"))
            for c in os.listdir(os.path.join(out, "cases")))
        ok = r.returncode != 0 and all(n in r.stderr for n in needles) and not started
        print(("ok   " if ok else "FAIL ") + " ".join(args) + " -> " + r.stderr.strip())
        if not ok:
            problems.append(name)

    expect_error("only", ["--suite", "quick", "--only", "nosuchcase"],
                 "--only nosuchcase: no such case in suite quick", "glass-column")
    expect_error("jobs", ["--suite", "quick", "--jobs", "-3"],
                 "--jobs = -3 is outside the allowed range [0, 1024]")
    expect_error("closure", ["--suite", "quick", "--closure", "nosuch"],
                 "--closure nosuch is not a registered closure", "beetstra")
    expect_error("set-key", ["--suite", "quick", "--set", "fluid.viscosity=1"],
                 "--set fluid.viscosity=1 (case glass-column)", "unknown scene key 'fluid.viscosity'")
    expect_error("set-range", ["--suite", "extremes", "--set", "packing.settle_stiffness=2"],
                 "--set packing.settle_stiffness=2", "outside the allowed range (0, 1]")
    # case parameters (--set case.<name>=<value>): declared names, ranges, and only where a case has one
    rd = ["--suite", "paper", "--only", "paper-rain-down-1.3"]
    expect_error("case-key", rd + ["--set", "case.U_packing=0.3"],
                 "unknown case parameter 'U_packing'", "case.U_pack, case.t_drop")
    expect_error("case-range", rd + ["--set", "case.U_pack=-0.3"],
                 "case.U_pack = -0.3 m/s is outside the allowed range [0.0001, 10]")
    expect_error("case-drop", rd + ["--set", "case.t_drop=5"],
                 "the drop must come before the case's end, run.duration = 2 s")
    expect_error("case-applies", ["--suite", "paper", "--only", "paper-water-0.9", "--set",
                                  "case.U_pack=0.3"],
                 "case paper-water-0.9 has no case.U_pack", "rain-down")
    # --seeds (the realisations): empty, reversed, non-numeric, too many, a seed too large,
    # and a second source of the seed
    seeds_allowed = "allowed: a count N (seeds 1 to N), a range A-B, a list A,B,C"
    for name, text, needle in [("seeds-empty", "", "--seeds '': empty"),
                               ("seeds-reversed", "5-2", "--seeds 5-2: the range 5-2 is reversed"),
                               ("seeds-text", "1,two", "'two' is not a non-negative integer"),
                               ("seeds-many", "1-65", "more than 64 seeds"),
                               ("seeds-large", "4294967296", "above the largest seed"),
                               ("seeds-repeated", "1-3,2", "seed 2 is repeated")]:
        expect_error(name, ["--suite", "quick", "--seeds", text], needle, seeds_allowed)
    expect_error("seeds-and-set", ["--suite", "quick", "--seeds", "2", "--set",
                                   "particles.seed=4"], "--set particles.seed=4 with --seeds 2")
    # the Slurm executor's options (checked before sbatch is looked for or anything submitted)
    expect_error("slurm-time", ["--suite", "quick", "--executor", "slurm", "--time", "1h"],
                 "--time 1h is not a Slurm time", "D-H:M:S")
    expect_error("slurm-mem", ["--suite", "quick", "--executor", "slurm", "--mem", "2GB"],
                 "--mem 2GB is not a memory size", "K, M, G or T")
    expect_error("slurm-poll", ["--suite", "quick", "--executor", "slurm", "--poll", "0"],
                 "--poll 0", "outside the allowed range (0, 3600]")
    expect_error("slurm-path", ["--suite", "quick", "--executor", "slurm"],
                 "--executor slurm needs sbatch on PATH", env={"PATH": "/nonexistent"})
    expect_error("executor", ["--suite", "quick", "--executor", "nosuch"], "--executor", "local")
    # a folder of the quick suite, rescored as the paper suite
    other = os.path.join(work, "rescore")
    os.makedirs(other)
    with open(os.path.join(other, "results.json"), "w") as f:
        json.dump({"suite": "quick", "cases": []}, f)
    r = subprocess.run([exe, "verify", "--suite", "paper", "--rescore", "--out", other],
                       capture_output=True, text=True, timeout=60)
    with open(os.path.join(other, "results.json")) as f:
        kept = json.load(f)
    ok = (r.returncode != 0 and "holds suite 'quick'" in r.stderr and kept["suite"] == "quick")
    print(("ok   " if ok else "FAIL ") + "--suite paper --rescore of a quick folder -> " +
          r.stderr.strip())
    if not ok:
        problems.append("rescore")
    # The campaign block (results.json): a fresh run's wall; a --resume adds its own and counts
    # itself; a --rescore keeps it as it was; a resume with no earlier results.json (the run
    # was killed before writing one) cannot know the lost wall: wall_complete false.
    camp = os.path.join(work, "campaign")
    def campaign(*extra):
        subprocess.run([exe, "verify", "--suite", "extremes", "--only", "dt-beyond-limit",
                        "--out", camp, *extra], capture_output=True, text=True, timeout=120)
        with open(os.path.join(camp, "results.json")) as f:
            return json.load(f)["campaign"]
    first = campaign()
    resumed = campaign("--resume")
    rescored = campaign("--rescore")
    os.remove(os.path.join(camp, "results.json"))
    lost = campaign("--resume")
    checks = [("fresh", first["resumes"] == 0 and first["wall_complete"] is True),
              ("resume", resumed["resumes"] == 1 and resumed["wall_s"] > first["wall_s"]
               and resumed["started_utc"] == first["started_utc"] and resumed["wall_complete"]),
              ("rescore", rescored == resumed),
              ("lost wall", lost["resumes"] == 1 and lost["wall_complete"] is False)]
    for name, ok in checks:
        print(("ok   " if ok else "FAIL ") + f"campaign after {name}" +
              ("" if ok else f": {first} {resumed} {rescored} {lost}"))
        if not ok:
            problems.append("campaign " + name)
    print(f"{len(problems)} failed")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
