#!/usr/bin/env python3
"""Bad scene input is refused before any step, naming the key, the value and the allowed range.

Reference: the project's input rules (README); each case below is one rule.
"""
import os
import subprocess
import sys
import tempfile

exe = sys.argv[1]
failures = []


def expect_error(args, *needles, toml=None):
    with tempfile.TemporaryDirectory() as tmp:
        if toml is not None:
            path = os.path.join(tmp, "bad.toml")
            with open(path, "w") as f:
                f.write(toml)
            args = [a.replace("SCENE", path) for a in args]
        r = subprocess.run([exe, *args], capture_output=True, text=True, timeout=60)
    ok = r.returncode != 0 and all(n in r.stderr for n in needles) and "[pack]" not in r.stdout
    print(("ok   " if ok else "FAIL ") + " ".join(args) + " -> " + r.stderr.strip())
    if not ok:
        failures.append(args)


expect_error(["run", "water-glass", "--set", "material.d=-1e-4"], "material.d = -0.0001", "(0, 0.1]")
expect_error(["run", "water-glass", "--set", "material.rho_p=900"], "rho_p = 900", "rho_f")
expect_error(["run", "water-glass", "--set", "fluid.eps_ceiling=1.5"], "fluid.eps_ceiling = 1.5", "(0, 1]")
expect_error(["run", "water-glass", "--set", "fluid.nope=1"], "unknown scene key 'fluid.nope'", "fluid.nx")
expect_error(["run", "water-glass", "--set", "fluid.closure=stokes"], "fluid.closure = 'stokes'", "beetstra")
expect_error(["run", "SCENE"], "unknown scene key 'dem.dtt'", toml="[dem]\ndtt = 1e-5\n")
expect_error(["run", "SCENE"], "inlet.times", toml="[inlet]\ntimes = [0.0, 1.0]\nvelocities = [1e-3]\n")
expect_error(["run", "water-glass", "--set", "dem.dt=0.5"], "dem.dt = 0.5", "(0, 0.01]")
expect_error(["run", "no-such-scene"], "no-such-scene", "water-glass")

expect_error(["run", "SCENE"], "the scene sets no key", "fluidbed scene --print", toml="")
expect_error(["run", "water-glass", "--set", "box.width=1e-9"], "box.width = 1e-09",
             "[material.d = 0.0002, 10]")
expect_error(["rnu", "water-glass"], "'rnu' is not a subcommand", "did you mean 'run'?")
expect_error(["frobnicate"], "'frobnicate' is not a subcommand", "subcommands: ")

# Cross-key limits, each blamed on the key that causes it (before packing, within seconds).
SMALL = ["--set", "particles.count=200", "--set", "box.width=0.003", "--set", "box.height=0.012",
         "--set", "fluid.nx=3", "--set", "fluid.ny=24", "--duration", "0.01"]
expect_error(["run", "water-glass", *SMALL, "--set", "inlet.velocities=[100]"],
             "inlet.velocities: the top velocity 100 m/s is outside the allowed range [0, 83.3")
expect_error(["run", "water-glass", *SMALL, "--set", "material.mu=10"],
             "material.mu = 10 Pa s", "allowed range material.mu <= about 0.29")
expect_error(["run", "water-glass", *SMALL, "--set", "fluid.nx=4096", "--set", "fluid.ny=65536"],
             "estimated memory", "fluid.nx x fluid.ny = 4096 x 65536", "run.memory_limit")
expect_error(["run", "water-glass", "--set", "particles.count=10000000", "--set", "box.width=1",
              "--set", "box.height=1", "--set", "run.memory_limit=1e12", "--duration", "1"],
             "estimated wall time", "particles.count = 10000000", "run.time_limit = 24 h")
expect_error(["run", "water-glass", *SMALL, "--set", "particles.count=2000"],
             "particles.count = 2000 is outside the allowed range [1, 770]", "box.width")
expect_error(["run", "water-glass", *SMALL, "--out", "/proc/fluidbed-cannot-write"],
             "--out /proc/fluidbed-cannot-write: cannot write there")
expect_error(["run", "water-glass", "--set", "dem.dt=1e-5"],
             "dem.dt = 1e-05 s is outside the allowed range (0, ", "estimated before packing")
expect_error(["dem", "--preset", "water-glass", "--mode", "3d"],
             "--mode = '3d' is not allowed; allowed: planar, full3d")
expect_error(["run", "--resume", "/nonexistent-run", "--duration", "1"],
             "--resume /nonexistent-run: not a run folder")


def expect_print(args, *needles):
    """A command that must succeed and print every needle (the TOML spellings of --set)."""
    r = subprocess.run([exe, *args], capture_output=True, text=True, timeout=60)
    ok = r.returncode == 0 and all(n in r.stdout for n in needles)
    print(("ok   " if ok else "FAIL ") + " ".join(args) + (" -> " + r.stderr.strip() if not ok else ""))
    if not ok:
        failures.append(args)


expect_print(["scene", "--print", "water-glass", "--set", "inlet.times=[0.0, 2.5]",
              "--set", "inlet.velocities=[1e-3, 2e-3]", "--set", 'inlet.profile="ramp"'],
             "times = [0, 2.5]", "velocities = [0.001, 0.002]", 'profile = "ramp"')
expect_print(["--version"], "fluidbed 0.1.0 (commit ")

print(f"{len(failures)} failed")
sys.exit(1 if failures else 0)
