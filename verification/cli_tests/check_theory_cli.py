#!/usr/bin/env python3
"""End-to-end check of `fluidbed theory`: JSON keys and the paper's numbers, list, sweep, errors.

References: the paper (u_mf = 3.9 mm/s at eps0 = 0.460; eps_mb = 0.543, u_mb = 8.4 mm/s) and
shared/spec/README.md items 1, 3 and 4; tolerances as in theory/tests/test_pbm.cpp.
"""
import json
import subprocess
import sys

exe = sys.argv[1]
failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)


def run(*args):
    return subprocess.run([exe, *args], capture_output=True, text=True)


r = run("theory", "--preset", "alumina-air", "--json")
check(r.returncode == 0, "theory --json exits 0")
j = json.loads(r.stdout)
for key in ("closure", "u_t", "u_mf", "eps_mb", "u_mb", "u_D_eps0", "u_K_eps0", "n_rz",
            "eps_mb_rz", "u_mb_rz"):
    check(key in j, f"key {key} present")
check(j["closure"] == "difelice", "default closure is difelice")
check(abs(j["u_mf"] / 3.9e-3 - 1) < 0.015, f"u_mf {j['u_mf']:.5g} = 3.9 mm/s within 1.5 %")
check(abs(j["eps_mb_rz"] - 0.543) < 0.003, f"eps_mb_rz {j['eps_mb_rz']:.4f} = 0.543 +- 0.003")
check(abs(j["u_mb_rz"] / 8.4e-3 - 1) < 0.03, f"u_mb_rz {j['u_mb_rz']:.5g} = 8.4 mm/s within 3 %")

r = run("theory", "--preset", "water-glass", "--json")
j = json.loads(r.stdout)
check(j["eps_mb"] is None and j["u_mb"] is None, "water-glass is stable: eps_mb, u_mb null")

r = run("theory", "--d", "70e-6", "--rho-p", "1000", "--rho-f", "1.205", "--mu", "1.8e-5",
        "--eps0", "0.46", "--closure", "beetstra", "--json")
check(r.returncode == 0 and json.loads(r.stdout)["closure"] == "beetstra", "explicit material, beetstra")

r = run("theory", "--list-closures")
check(r.returncode == 0 and all(n in r.stdout for n in
      ("difelice", "richardson-zaki", "wen-yu", "ergun", "gidaspow", "beetstra", "rong")),
      "--list-closures lists all seven")

r = run("theory", "--preset", "alumina-air", "--sweep", "50")
rows = [l.split() for l in r.stdout.splitlines() if not l.startswith("#")]
check(len(rows) == 50 and abs(float(rows[0][0]) - 0.46) < 1e-12, "--sweep prints 50 rows from eps0")

r = run("theory", "--preset", "alumina-air", "--mu", "-1")
check(r.returncode != 0 and "mu = -1" in r.stderr and "allowed range" in r.stderr,
      "negative viscosity is refused naming key, value and range: " + r.stderr.strip())
r = run("theory", "--preset", "alumina-air", "--closure", "stokes")
check(r.returncode != 0 and "stokes" in r.stderr and "difelice" in r.stderr, "unknown closure refused")

print(f"{len(failures)} failed")
sys.exit(1 if failures else 0)
