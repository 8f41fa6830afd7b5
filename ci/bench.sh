#!/usr/bin/env bash
# The benchmark job: set-up (ci/setup.sh), the Google Benchmark cases, the LAMMPS peer on the
# same settled bed, and the machine they ran on. Usage: ci/bench.sh OUTDIR [--quick]
#
# Writes OUTDIR/bm_dem_step.json and OUTDIR/bm_coupled.json (Google Benchmark JSON),
# OUTDIR/peer.json (LAMMPS against our DEM step, one core each) and OUTDIR/machine.json.
# Compare two runs with benchmarks/compare_baseline.py BASELINE_DIR OUTDIR.
#
# Bed size: the paper's beds (water-glass 15000, alumina-air 10000 particles) unless
# FLUIDBED_BENCH_PARTICLES sets another count for every bed (--quick: 500). Packing is set-up,
# not timed: about 50 s for the water bed on one core (the water-glass scene's soft settling). Packed DEM
# beds are cached in FLUIDBED_DEM_CACHE (default BUILD/dem-cache, one file per scene and size);
# coupled beds are not. Measured totals of this script: see benchmarks/README.md.
#
# FLUIDBED_BUILD sets the build folder; FLUIDBED_BUILD_LOCK, if set, is a lock file the set-up
# build runs under (flock), for machines shared with other builds.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
usage="usage: ci/bench.sh OUTDIR [--quick]"
out="" quick=0
for a in "$@"; do
  case $a in
    --quick) quick=1 ;;
    -h|--help) echo "$usage"; exit 0 ;;
    -*) echo "ci/bench.sh: option '$a' unknown; $usage" >&2; exit 2 ;;
    *) [[ -z $out ]] || { echo "ci/bench.sh: more than one OUTDIR; $usage" >&2; exit 2; }; out=$a ;;
  esac
done
[[ -n $out ]] || { echo "ci/bench.sh: OUTDIR missing; $usage" >&2; exit 2; }
build="${FLUIDBED_BUILD:-$here/build}"
py=/usr/bin/python3

if [[ -n ${FLUIDBED_BUILD_LOCK:-} ]]; then
  flock "$FLUIDBED_BUILD_LOCK" "$here/ci/setup.sh" "$build"
else
  "$here/ci/setup.sh" "$build"
fi

if ((quick)); then export FLUIDBED_BENCH_PARTICLES="${FLUIDBED_BENCH_PARTICLES:-500}"; fi
if [[ -n ${FLUIDBED_BENCH_PARTICLES:-} ]]; then
  [[ $FLUIDBED_BENCH_PARTICLES =~ ^[1-9][0-9]*$ ]] ||
    { echo "ci/bench.sh: FLUIDBED_BENCH_PARTICLES = '$FLUIDBED_BENCH_PARTICLES' is not a positive integer" >&2; exit 2; }
fi
# the peer needs LAMMPS (Debian's lammps, GRANULAR package): installed here when missing
if ! command -v lmp > /dev/null && command -v apt-get > /dev/null && [[ $(id -u) == 0 ]]; then
  echo "[bench] installing lammps (Debian) for the peer"
  apt-get install -y -q lammps > /dev/null 2>&1 || echo "[bench] apt-get install lammps failed; peer.json gets a note"
fi
# Repeated runs of one benchmark on this VM spread by up to +-25 % (500-particle bed, serial
# code, quiet machine); the median of the repetitions is what compare_baseline.py compares.
reps="${FLUIDBED_BENCH_REPETITIONS:-5}"
[[ $reps =~ ^[1-9][0-9]*$ ]] ||
  { echo "ci/bench.sh: FLUIDBED_BENCH_REPETITIONS = '$reps' is not a positive integer" >&2; exit 2; }
cache="${FLUIDBED_DEM_CACHE:-$build/dem-cache}"
export FLUIDBED_DEM_CACHE="$cache"
mkdir -p "$out"
out="$(cd "$out" && pwd)"
started=$(date +%s)

machine_json() {  # $1: phase (start | end)
  "$py" - "$out/machine.json" "$1" "$here" "${FLUIDBED_BENCH_PARTICLES:-0}" "$quick" \
    "$(( $(date +%s) - started ))" <<'PY'
import json, os, subprocess, sys, time
path, phase, repo, particles, quick, elapsed = sys.argv[1:7]
def git(*a):
    try:
        return subprocess.run(["git", "-C", repo, *a], capture_output=True, text=True, check=True).stdout.strip()
    except Exception:
        return None
m = {}
if phase == "end" and os.path.exists(path):
    m = json.load(open(path))
model = None
for line in open("/proc/cpuinfo"):
    if line.startswith("model name"):
        model = line.split(":", 1)[1].strip(); break
load = [float(x) for x in open("/proc/loadavg").read().split()[:3]]
if phase == "start":
    m.update({"nproc": os.cpu_count(), "cpu_model": model,
              "hostname": os.uname().nodename,
              "commit": git("rev-parse", "--short=12", "HEAD"),
              "tree_dirty": bool(git("status", "--porcelain", "--untracked-files=no")),
              "date": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
              "particles": int(particles) or "paper", "quick": quick == "1",
              "repetitions": int(os.environ.get("FLUIDBED_BENCH_REPETITIONS", "5")),
              "loadavg_start": load})
else:
    m["loadavg_end"] = load
    m["wall_seconds"] = int(elapsed)
json.dump(m, open(path, "w"), indent=2)
print(f"[bench] {phase}: load average {load[0]:.2f} {load[1]:.2f} {load[2]:.2f}")
PY
}

machine_json start
echo "[bench] ${FLUIDBED_BENCH_PARTICLES:-paper-size} particles per bed, DEM cache $cache"
for exe in bm_dem_step bm_coupled bm_machine; do
  echo "[bench] $exe"
  "$build/benchmarks/$exe" --benchmark_out="$out/$exe.json" --benchmark_out_format=json \
    --benchmark_repetitions="$reps"
done

# Peer: LAMMPS on the settled water-glass bed that bm_dem_step used, at its dt, one core each
# (as benchmarks/lammps/compare.sh does). Ours is `fluidbed dem --bench-steps` on that bed.
scene=water-glass
if [[ -n ${FLUIDBED_BENCH_PARTICLES:-} ]]; then ckpt="$cache/$scene-$FLUIDBED_BENCH_PARTICLES.ckpt"; else ckpt="$cache/$scene.ckpt"; fi
peer_n=$("$py" -c 'import sys; print(sys.argv[1] or 15000)' "${FLUIDBED_BENCH_PARTICLES:-}")
dt=$("$py" - "$out/bm_dem_step.json" "$scene" <<'PY'
import json, sys
for b in json.load(open(sys.argv[1]))["benchmarks"]:
    if b["name"].startswith(f"BM_dem_step/{sys.argv[2]}/threads:1/"):
        print(repr(b["dt"])); break
else:
    sys.exit(f"ci/bench.sh: no BM_dem_step/{sys.argv[2]}/threads:1 in {sys.argv[1]}")
PY
)
# about 2 s of our steps, 1e7 particle-steps at least
steps=$(( 40000000 / peer_n )); ((steps >= 1000)) || steps=1000
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
echo "[bench] peer: $scene, dt = $dt s, $steps steps"
rc=0
OMP_NUM_THREADS=1 "$build/verification/fluidbed" dem --preset "$scene" --from "$ckpt" \
  --dt "$dt" --bench-steps "$steps" --out "$tmp" --json > "$tmp/ours.json" || rc=$?
((rc == 0 || rc == 3)) || { echo "ci/bench.sh: fluidbed dem failed (exit $rc)" >&2; exit 1; }
# ours on 2 threads, same bed and steps (the thread scaling of the same run)
rc=0
"$build/verification/fluidbed" dem --preset "$scene" --from "$ckpt" --threads 2 \
  --dt "$dt" --bench-steps "$steps" --json > "$tmp/ours2.json" || rc=$?
((rc == 0 || rc == 3)) || { echo "ci/bench.sh: fluidbed dem --threads 2 failed (exit $rc)" >&2; exit 1; }
lmp_bin=$(command -v lmp || true)
if [[ -n $lmp_bin ]]; then
  read -r mass skin W H < <("$py" - "$tmp/bed.data" <<'PY'
import math, sys
lines = open(sys.argv[1]).read().splitlines()
W = next(l.split()[1] for l in lines if l.endswith("xlo xhi"))
H = next(l.split()[1] for l in lines if l.endswith("ylo yhi"))
atoms = lines[lines.index("Atoms # sphere") + 2].split()
d, rho = float(atoms[2]), float(atoms[3])
print(repr(rho * math.pi / 6 * d**3), repr(0.2 * d), W, H)
PY
)
  (cd "$tmp" && OMP_NUM_THREADS=1 "$lmp_bin" -in "$here/benchmarks/lammps/in.settled_bed" \
     -log lammps.log -screen none -var data bed.data -var mass "$mass" -var E 1e8 -var nu 0.25 \
     -var e 0.9 -var mu 0.3 -var dt "$dt" -var steps "$steps" -var W "$W" -var H "$H" \
     -var skin "$skin") || echo "[bench] lmp failed (exit $?); peer.json gets a note"
fi
"$py" - "$out/peer.json" "$tmp/ours.json" "$tmp/lammps.log" "$scene" "$dt" "$steps" "$lmp_bin" \
  "$peer_n" "$tmp/ours2.json" <<'PY'
import json, os, re, sys
path, ours_path, log, scene, dt, steps, lmp, particles, ours2_path = sys.argv[1:10]
ours = json.load(open(ours_path))
ours2 = json.load(open(ours2_path))
p = {"peer": "LAMMPS GRANULAR, 1 core", "scene": scene, "dt": float(dt), "steps": int(steps),
     "particles": int(particles),
     "ours_ns_per_particle_step": ours["ns_per_particle_step"],
     "ours_2_threads_ns_per_particle_step": ours2["ns_per_particle_step"],
     "ours_speedup_2_threads": ours["ns_per_particle_step"] / ours2["ns_per_particle_step"],
     "peer_ns_per_particle_step": None, "ratio_peer_over_ours": None,
     "ours": "fluidbed dem --bench-steps, OMP_NUM_THREADS=1, same bed and dt",
     "peer_input": "benchmarks/lammps/in.settled_bed"}
text = open(log).read() if os.path.exists(log) else ""
v = re.search(r"^LAMMPS \(([^)]*)\)", text, re.M)
if v:
    p["peer"] = f"LAMMPS {v.group(1)} GRANULAR, 1 core"
m = re.search(r"Loop time of ([0-9.eE+-]+) on 1 procs for (\d+) steps with (\d+) atoms", text)
if m:
    t, n, a = float(m.group(1)), int(m.group(2)), int(m.group(3))
    p["particles"] = a
    p["peer_ns_per_particle_step"] = t / (n * a) * 1e9
    p["ratio_peer_over_ours"] = p["peer_ns_per_particle_step"] / p["ours_ns_per_particle_step"]
elif not lmp:
    p["note"] = "lmp not found on PATH (Debian package lammps); the peer was not measured"
else:
    p["note"] = f"{lmp} ran but its log has no 'Loop time' line; the peer was not measured"
if ours.get("unstable"):
    p["note"] = (p.get("note", "") + " ours went unstable: " + ours["unstable"]).strip()
json.dump(p, open(path, "w"), indent=2)
r = p["ratio_peer_over_ours"]
print(f"[bench] peer: ours {p['ours_ns_per_particle_step']:.1f} ns/particle-step "
      f"(2 threads {p['ours_2_threads_ns_per_particle_step']:.1f}, x{p['ours_speedup_2_threads']:.2f}), "
      + (f"{p['peer']} {p['peer_ns_per_particle_step']:.1f}, ratio {r:.2f}" if r else p["note"]))
PY

machine_json end

# Against the stored baseline (benchmarks/baseline), when it was measured at this bed size:
# OUTDIR/compare.json. Regressions are reported, not failed (a shared machine's load moves the
# numbers); benchmarks/compare_baseline.py exits 1 on them for a gate.
baseline="$here/benchmarks/baseline"
if [[ -f $baseline/machine.json && $out != "$baseline" ]]; then
  bn=$("$py" -c 'import json, sys; print(json.load(open(sys.argv[1])).get("particles"))' "$baseline/machine.json")
  if [[ $bn == "${FLUIDBED_BENCH_PARTICLES:-paper}" ]]; then
    rc=0
    "$py" "$here/benchmarks/compare_baseline.py" "$baseline" "$out" --json "$out/compare.json" || rc=$?
    ((rc <= 1)) || exit "$rc"
  else
    echo "[bench] not compared with $baseline: it has $bn particles per bed, this run ${FLUIDBED_BENCH_PARTICLES:-paper}"
  fi
fi
echo "[bench] done in $(( $(date +%s) - started )) s: $out"
