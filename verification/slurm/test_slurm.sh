#!/usr/bin/env bash
# verify:slurm -- the Slurm executor against a real single-node Slurm on this machine.
#
# Starts munged, slurmctld and slurmd on localhost with a configuration written here (free
# ports, state under a temporary folder), then:
#   1. runs extremes cases through `verify --executor slurm` and locally: the records must be
#      equal (measured, theory, pass; wall times aside);
#   2. runs quick's alumina-2d-5.0 through Slurm with checkpoints every 3 s, cancels its task
#      (scancel) once a checkpoint is written: verify must report it failed to run (exit 2);
#      `verify --resume --executor slurm` resubmits it, the task resumes from the checkpoint, and
#      its records must equal those of the same case run locally without a stop;
#   3. kills verify itself (not the task) mid-run: a fresh run of the folder must be refused
#      while the task runs; --resume must adopt the running task (no second submission) and
#      gather the same records.
# Exits 77 (CTest: skipped, with the reason printed) where Slurm cannot start here: not root,
# packages missing, or a daemon that does not come up.
# Usage: test_slurm.sh FLUIDBED_BINARY
set -uo pipefail
fluidbed="$(realpath "$1")"
py=/usr/bin/python3
keep=0
skip() { echo "SKIPPED: $*"; exit 77; }
fail() { echo "FAILED: $*"; keep=1; exit 1; }

[ "$(id -u)" -eq 0 ] || skip "slurmd runs jobs as root here and this is not root"
for p in munged mungekey slurmctld slurmd sbatch squeue scancel scontrol; do
  command -v "$p" >/dev/null || skip "$p is not installed (Debian: munge, slurmctld, slurmd, slurm-client; ci/setup.sh installs them)"
done

work="$(mktemp -d /tmp/fluidbed-slurm.XXXXXX)"
daemons=()      # munged, slurmctld, slurmd: children of this script, in the foreground (-F, -D)
verify_pid=""   # a verify in the background
stop_all() {
  [ -n "$verify_pid" ] && kill "$verify_pid" 2>/dev/null
  if [ ${#daemons[@]} -gt 0 ]; then  # cancel every job and wait for the queue to empty
    squeue -h -o %A 2>/dev/null | xargs -r scancel 2>/dev/null
    for _ in $(seq 40); do [ -z "$(squeue -h -o %A 2>/dev/null)" ] && break; sleep 0.5; done
    kill "${daemons[@]}" 2>/dev/null
    wait "${daemons[@]}" 2>/dev/null
  fi
  pkill -f "$work/" 2>/dev/null  # anything left that runs from the work folder
  if [ $keep -eq 1 ]; then echo "[slurm] kept for its logs: $work"; else rm -rf "$work"; fi
}
trap stop_all EXIT
trap 'exit 143' TERM INT
mkdir -p "$work/state" "$work/spool"
mungekey -c -k "$work/munge.key" || skip "mungekey cannot create a key"
munged -F --force -S "$work/munge.socket" --key-file="$work/munge.key" --log-file="$work/munged.log" \
  --pid-file="$work/munged.pid" --seed-file="$work/munged.seed" >"$work/munged.out" 2>&1 &
daemons+=($!)
for _ in $(seq 20); do [ -S "$work/munge.socket" ] && break; sleep 0.25; done
[ -S "$work/munge.socket" ] || skip "munged does not start: $(tail -n 3 "$work/munged.log" 2>/dev/null)"

read -r port_ctld port_d < <($py -c '
import socket
s=[socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')
host="$(hostname -s)"
cpus="$(nproc)"
cat > "$work/slurm.conf" <<CONF
# A single-node Slurm for the fluidbed executor test (written by test_slurm.sh)
ClusterName=fluidbedtest
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$work/munge.socket
CredType=cred/munge
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldPort=$port_ctld
SlurmdPort=$port_d
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
ReturnToService=2
MpiDefault=none
MinJobAge=3600
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$work/slurm.conf"
slurmctld -D -f "$SLURM_CONF" >"$work/slurmctld.out" 2>&1 &
daemons+=($!)
sleep 1
kill -0 "${daemons[1]}" 2>/dev/null || skip "slurmctld does not start: $(tail -n 3 "$work/slurmctld.log" "$work/slurmctld.out" 2>/dev/null)"
slurmd -D -f "$SLURM_CONF" >"$work/slurmd.out" 2>&1 &
daemons+=($!)
for _ in $(seq 60); do
  sinfo -h -o %T 2>/dev/null | grep -q idle && break
  sleep 1
done
sinfo -h -o %T 2>/dev/null | grep -q idle || skip "the Slurm node does not come up: $(tail -n 3 "$work/slurmd.log" 2>/dev/null)"
echo "[slurm] single-node Slurm up on $host (ports $port_ctld, $port_d)"

# The records of two results.json must be equal: name, measured, theory, pass.
same_records() {
  $py - "$1" "$2" <<'PY'
import json, math, sys
def recs(p):
    return {r["name"]: r for r in json.load(open(p))["cases"]}
a, b = recs(sys.argv[1]), recs(sys.argv[2])
if sorted(a) != sorted(b):
    sys.exit(f"record names differ: {sorted(a)} vs {sorted(b)}")
bad = []
for n in a:
    for k in ("measured", "theory", "pass"):
        x, y = a[n].get(k), b[n].get(k)
        same = x == y or (isinstance(x, float) and isinstance(y, float) and math.isnan(x) and math.isnan(y))
        if not same:
            bad.append(f"{n}.{k}: {x!r} vs {y!r}")
if bad:
    sys.exit("records differ: " + "; ".join(bad))
print(f"[slurm] {len(a)} records equal")
PY
}

# 1. Equal records through Slurm and locally.
ex_cases=(dt-near-limit dilute-suspension negative-diameter unknown-key)
"$fluidbed" verify --suite extremes --only "${ex_cases[@]}" --out "$work/ex-local" --jobs 2 >"$work/ex-local.log" 2>&1 \
  || fail "local extremes run: $(tail -n 5 "$work/ex-local.log")"
"$fluidbed" verify --suite extremes --only "${ex_cases[@]}" --out "$work/ex-slurm" \
  --executor slurm --partition test --time 10 --poll 1 >"$work/ex-slurm.log" 2>&1 \
  || fail "slurm extremes run: $(tail -n 5 "$work/ex-slurm.log")"
grep -q "Slurm task" "$work/ex-slurm.log" || fail "the slurm run did not go through sbatch"
same_records "$work/ex-local/results.json" "$work/ex-slurm/results.json" || fail "extremes: slurm and local records differ"

# 2. A task cancelled mid-run, recovered by --resume from its checkpoint.
case_name=alumina-2d-5.0
"$fluidbed" verify --suite quick --only $case_name --out "$work/q-local" --jobs 1 >"$work/q-local.log" 2>&1 \
  || fail "local $case_name run: $(tail -n 5 "$work/q-local.log")"
"$fluidbed" verify --suite quick --only $case_name --out "$work/q-slurm" --checkpoint-every 3 \
  --executor slurm --poll 1 >"$work/q-slurm-1.log" 2>&1 &
verify_pid=$!
ckpt="$work/q-slurm/cases/$case_name/case_state.json"  # written last, after the checkpoint
for _ in $(seq 600); do [ -f "$ckpt" ] && break; sleep 0.5; done
[ -f "$ckpt" ] || fail "no checkpoint of $case_name within 300 s"
job="$($py -c 'import json,sys; print(json.load(open(sys.argv[1]))[0]["job"])' "$work/q-slurm/slurm/jobs.json")"
scancel "${job}_0" || fail "scancel ${job}_0"
wait $verify_pid
rc=$?
verify_pid=""
[ $rc -eq 2 ] || fail "verify after the cancelled task exited $rc, not 2 (a case failed to run): $(tail -n 5 "$work/q-slurm-1.log")"
grep -q "FAILED TO RUN (CANCELLED" "$work/q-slurm-1.log" || fail "the cancelled task is not reported as cancelled: $(grep finished "$work/q-slurm-1.log")"
[ -f "$work/q-slurm/cases/$case_name/case.json" ] && fail "the cancelled case has a case.json"
echo "[slurm] task ${job}_0 cancelled after its checkpoint; verify reported it failed to run"
"$fluidbed" verify --suite quick --only $case_name --out "$work/q-slurm" --checkpoint-every 3 --resume \
  --executor slurm --poll 1 >"$work/q-slurm-2.log" 2>&1 || fail "resume: $(tail -n 5 "$work/q-slurm-2.log")"
resumed="$($py -c 'import json,sys; print(json.load(open(sys.argv[1]))["runs"][sys.argv[2]]["resumed_from"])' "$work/q-slurm/results.json" $case_name)"
[ "$resumed" != "None" ] || fail "the resubmitted task did not resume from its checkpoint (run.resumed_from is null)"
echo "[slurm] the resubmitted task resumed from its checkpoint at t = $resumed s"
same_records "$work/q-local/results.json" "$work/q-slurm/results.json" || fail "$case_name: resumed slurm and local records differ"

# 3. verify itself stopped (killed) while its task runs: --resume adopts the running task
#    instead of submitting it again, and gathers its records.
"$fluidbed" verify --suite quick --only $case_name --out "$work/q-adopt" --checkpoint-every 3 --executor slurm --poll 1 \
  >"$work/q-adopt-1.log" 2>&1 &
verify_pid=$!
packed="$work/q-adopt/cases/$case_name/packed.ckpt"  # the packed bed: a fresh run's cleaning deletes it
for _ in $(seq 600); do [ -s "$packed" ] && [ -s "$work/q-adopt/cases/$case_name/timeseries.csv" ] && break; sleep 0.5; done
[ -s "$packed" ] || fail "$case_name did not pack within 300 s"
kill -9 $verify_pid
wait $verify_pid 2>/dev/null
verify_pid=""
if "$fluidbed" verify --suite quick --only $case_name --out "$work/q-adopt" --executor slurm \
  --poll 1 >"$work/q-adopt-fresh.log" 2>&1; then
  fail "a fresh run (no --resume) of a folder whose task still runs was not refused"
fi
grep -q "$case_name (task .*RUNNING).*give --resume to adopt them" "$work/q-adopt-fresh.log" \
  || fail "the refusal does not name the live task and --resume: $(tail -n 2 "$work/q-adopt-fresh.log")"
[ -s "$packed" ] || fail "the refused run cleaned the running case's folder (its packed bed is gone)"
"$fluidbed" verify --suite quick --only $case_name --out "$work/q-adopt" --checkpoint-every 3 --resume --executor slurm \
  --poll 1 >"$work/q-adopt-2.log" 2>&1 || fail "resume after verify was killed: $(tail -n 5 "$work/q-adopt-2.log")"
grep -q "(adopted, RUNNING)" "$work/q-adopt-2.log" || fail "the running task was not adopted: $(grep started "$work/q-adopt-2.log")"
submissions="$($py -c 'import json,sys; print(len(json.load(open(sys.argv[1]))))' "$work/q-adopt/slurm/jobs.json")"
[ "$submissions" = 1 ] || fail "the adopted case was submitted again ($submissions submissions)"
echo "[slurm] verify killed mid-run; --resume adopted the running task (1 submission)"
same_records "$work/q-local/results.json" "$work/q-adopt/results.json" || fail "$case_name: adopted slurm and local records differ"
echo "3 passed, 0 failed"
