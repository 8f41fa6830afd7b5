#!/usr/bin/python3
"""Every AVX2 / AVX-512 clone (target_clones, solver/src/target_clones.hpp) that writes the
ymm0-15 / zmm0-15 registers must execute vzeroupper before it returns.

Why: without it the upper halves stay dirty, and every SSE instruction of the portable code that
runs next pays for it. Measured on this project (2026-12-23, ce73542's parent): one pressure
product whose AVX-512 clone lacked vzeroupper (GCC 12 left it out of a clone that called a
default-target lambda) made the DEM's step 25 % slower and the fluid step 25 % slower, with no
value changed. zmm16-31 carry no such state (GCC uses them without vzeroupper).

Usage: check_clone_vzeroupper.py FILE... (objects, archives or executables). Prints each clone
checked; exits 1 naming the clones without vzeroupper, 2 when no clone was found at all (the
check would then prove nothing).
"""
import re
import subprocess
import sys

HEADER = re.compile(r"^[0-9a-f]+ <(.+)>:$")
LOW_WIDE = re.compile(r"%(?:ymm|zmm)(?:[0-9]|1[0-5])\b")


def functions(path):
    out = subprocess.run(["objdump", "-d", "-C", "--no-show-raw-insn", path], check=True,
                         capture_output=True, text=True).stdout
    name, body = None, []
    for line in out.splitlines():
        m = HEADER.match(line)
        if m:
            if name is not None:
                yield name, body
            name, body = m.group(1), []
        elif name is not None:
            body.append(line)
    if name is not None:
        yield name, body


def main(paths):
    clones, bad = 0, []
    for path in paths:
        for name, body in functions(path):
            if "[clone .avx2]" not in name and "[clone .avx512f]" not in name:
                continue
            clones += 1
            wide = any(LOW_WIDE.search(l) for l in body)
            has_vzu = any("vzeroupper" in l for l in body)
            if wide and not has_vzu:
                bad.append(name)
    print(f"{clones} instruction-set clones checked in {', '.join(paths)}")
    if clones == 0:
        print("no AVX2 / AVX-512 clone found: nothing was checked")
        return 2
    for name in bad:
        print(f"MISSING vzeroupper: {name} writes ymm/zmm 0-15 and never clears the upper state")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
