#!/usr/bin/env bash
# A sweep through a real Slurm: installs slurm-wlm and munge (Debian), starts slurmctld and
# slurmd on this machine as a one-node cluster (its own slurm.conf in a temporary folder,
# nothing in /etc/slurm touched), submits a sweep of four 8 mm gate runs with
# `remous sweep --slurm --submit`, requeues one task while it runs, waits for the array, and
# checks that every run's files are byte-identical to the same run made with `remous run`
# (run.json aside) and that the requeued task went on from its checkpoint.
#
#   scripts/slurm-test.sh [path/to/remous]    (default target/release/remous; needs root)
#
# Exit 0: all checks hold. Exit 1: a check failed. Exit 77: Slurm could not be installed or
# started here (not a failure of remous; the message says why).
set -euo pipefail
cd "$(dirname "$0")/.."
REMOUS=$(realpath "${1:-target/release/remous}")
skip() { echo "slurm-test: skipped: $*" >&2; exit 77; }
fail() { echo "slurm-test: FAILED: $*" >&2; exit 1; }
[ "$(id -u)" = 0 ] || skip "needs root (daemons, munge)"
[ -x "$REMOUS" ] || fail "no remous binary at $REMOUS"

if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
    export DEBIAN_FRONTEND=noninteractive
    { apt-get update -qq && apt-get install -y -qq slurm-wlm munge; } >/dev/null 2>&1 \
        || skip "apt-get install slurm-wlm munge failed"
fi

WORK=$(mktemp -d /tmp/remous-slurm.XXXXXX)
PIDS=()
cleanup() {
    for p in "${PIDS[@]}"; do kill "$p" 2>/dev/null || true; done
    [ -f "$WORK/slurmctld.pid" ] && kill "$(cat "$WORK/slurmctld.pid")" 2>/dev/null || true
    [ -f "$WORK/slurmd.pid" ] && kill "$(cat "$WORK/slurmd.pid")" 2>/dev/null || true
    sleep 1
}
trap cleanup EXIT

# munge
if ! munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
    if [ ! -f /etc/munge/munge.key ]; then
        dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 2>/dev/null
        chown munge:munge /etc/munge/munge.key && chmod 400 /etc/munge/munge.key
    fi
    mkdir -p /run/munge /var/log/munge /var/lib/munge
    chown munge:munge /run/munge /var/log/munge /var/lib/munge
    su -s /bin/sh munge -c /usr/sbin/munged || skip "munged does not start"
    sleep 1
    munge -n | unmunge >/dev/null 2>&1 || skip "munge does not authenticate"
fi

# a one-node cluster of its own
HOST=$(hostname)
CPUS=$(nproc)
mkdir -p "$WORK/state" "$WORK/spool"
export SLURM_CONF="$WORK/slurm.conf"
cat > "$SLURM_CONF" <<EOF
ClusterName=remous-test
SlurmctldHost=$HOST
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
StateSaveLocation=$WORK/state
SlurmdSpoolDir=$WORK/spool
SlurmctldPidFile=$WORK/slurmctld.pid
SlurmdPidFile=$WORK/slurmd.pid
SlurmctldLogFile=$WORK/slurmctld.log
SlurmdLogFile=$WORK/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
JobAcctGatherType=jobacct_gather/none
MpiDefault=none
NodeName=$HOST CPUs=$CPUS RealMemory=4000 State=UNKNOWN
PartitionName=test Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
EOF
slurmctld -f "$SLURM_CONF" || skip "slurmctld does not start ($WORK/slurmctld.log)"
slurmd -f "$SLURM_CONF" || skip "slurmd does not start ($WORK/slurmd.log)"
for _ in $(seq 30); do
    sinfo -h -o %t 2>/dev/null | grep -q idle && break
    sleep 1
done
sinfo -h -o %t | grep -q idle || skip "the node does not come up: $(sinfo 2>&1 | tail -1)"
echo "slurm-test: one-node cluster up ($(sinfo -V), $CPUS CPUs)"

# four runs of the gate case at 8 mm: two closures, two end times
cat > "$WORK/sweep.toml" <<EOF
[sweep]
version = 1
name = "slurm-test"
backend = "cpu"

[[group]]
case = "$PWD/cases/janosi_d38.toml"
vary = { closure = ["laminar", "k-epsilon"], t_end = [0.3, 0.6] }
set = { "numerics.dr_m" = 0.008 }
EOF
SWEEP="$WORK/sweep"
JOB=$("$REMOUS" sweep "$WORK/sweep.toml" --out "$SWEEP" --slurm --cpus-per-task 1 --submit)
echo "slurm-test: submitted job $JOB"
# the longest run (k-epsilon to 0.6 s, task 3): requeue it once it has a checkpoint
LONG=$(sed -n 4p "$SWEEP/runs.txt")
for _ in $(seq 240); do
    [ -f "$SWEEP/$LONG/checkpoint.bin" ] && break
    sleep 0.5
done
[ -f "$SWEEP/$LONG/checkpoint.bin" ] || fail "task 3 ($LONG) wrote no checkpoint: $(cat "$SWEEP"/logs/task-3.out 2>/dev/null)"
sleep 2
scontrol requeue "${JOB}_3" || fail "scontrol requeue ${JOB}_3"
echo "slurm-test: requeued task 3 ($LONG) mid-run"
for _ in $(seq 600); do
    [ -z "$(squeue -h -j "$JOB" 2>/dev/null)" ] && break
    sleep 1
done
[ -z "$(squeue -h -j "$JOB")" ] || fail "the array did not finish in 10 minutes: $(squeue -j "$JOB")"
"$REMOUS" sweep status "$SWEEP" || fail "not every run completed"
grep -q "restart 1" "$SWEEP/logs/task-3.out" || fail "task 3 did not run again: $(cat "$SWEEP/logs/task-3.out")"
grep -q "resuming\|resumed" "$SWEEP/logs/task-3.out" "$SWEEP/$LONG/run.json" 2>/dev/null \
    || python3 -c "import json,sys; sys.exit(0 if json.load(open('$SWEEP/$LONG/run.json'))['interruptions'] else 1)" \
    || fail "task 3 did not go on from its checkpoint: $(cat "$SWEEP/logs/task-3.out")"

# the same runs by remous run, compared file by file
while read -r RUN; do
    "$REMOUS" run "$SWEEP/cases/$RUN.toml" --out "$WORK/ref/$RUN" --backend cpu --quiet 2>/dev/null
    for f in "$WORK/ref/$RUN"/*; do
        name=$(basename "$f")
        [ "$name" = run.json ] && continue
        cmp -s "$f" "$SWEEP/$RUN/$name" || fail "$RUN/$name differs from remous run's"
    done
    n_ref=$(ls "$WORK/ref/$RUN" | wc -l)
    n_got=$(ls "$SWEEP/$RUN" | wc -l)
    [ "$n_ref" = "$n_got" ] || fail "$RUN: $n_got files, remous run wrote $n_ref"
    echo "slurm-test: $RUN: $((n_ref - 1)) files identical to remous run's"
done < "$SWEEP/runs.txt"
echo "slurm-test: passed (job $JOB; task 3 requeued and resumed)"
rm -rf "$WORK"
