#!/usr/bin/env bash
# A sweep through a real Slurm: installs slurm-wlm and munge (Debian), starts slurmctld and
# slurmd on this machine as a one-node cluster (its own slurm.conf in a temporary folder,
# nothing in /etc/slurm touched), submits a sweep of four 8 mm gate runs with
# `remous sweep --slurm --submit`, requeues one task while it runs, waits for the array, and
# checks that every run's files are byte-identical to the same run made with `remous run`
# (run.json aside) and that the requeued task went on from its checkpoint; then a run longer
# than its task's time limit, which requeues itself at the limit until it completes; and that
# every daemon it started has stopped at its end.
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
MUNGED_STARTED=
# stop what this script started (slurmctld, slurmd, and munged where it started it), and wait
# until they are gone
cleanup() {
    local pids=()
    for f in "$WORK/slurmctld.pid" "$WORK/slurmd.pid"; do
        [ -f "$f" ] && pids+=("$(cat "$f")")
    done
    if [ -n "$MUNGED_STARTED" ] && [ -f /run/munge/munged.pid ]; then
        pids+=("$(cat /run/munge/munged.pid)")
    fi
    for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
    for _ in $(seq 20); do
        local alive=
        for p in "${pids[@]}"; do kill -0 "$p" 2>/dev/null && alive=1; done
        [ -z "$alive" ] && break
        sleep 0.5
    done
    for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null || true; done
}
trap cleanup EXIT
# wait for job $1 to leave the queue, at most $2 seconds
wait_for() {
    for _ in $(seq "$2"); do
        [ -z "$(squeue -h -j "$1" 2>/dev/null)" ] && return 0
        sleep 1
    done
    fail "job $1 did not finish in $2 s: $(squeue -j "$1")"
}
# the run $2 of the sweep in $1 made again by remous run: every file but run.json the same
same_as_run() {
    local sweep=$1 run=$2
    "$REMOUS" run "$sweep/cases/$run.toml" --out "$WORK/ref/$run" --backend cpu --quiet 2>/dev/null
    for f in "$WORK/ref/$run"/*; do
        local name
        name=$(basename "$f")
        [ "$name" = run.json ] && continue
        cmp -s "$f" "$sweep/$run/$name" || fail "$run/$name differs from remous run's"
    done
    local n_ref n_got
    n_ref=$(ls "$WORK/ref/$run" | wc -l)
    n_got=$(ls "$sweep/$run" | wc -l)
    [ "$n_ref" = "$n_got" ] || fail "$run: $n_got files, remous run wrote $n_ref"
    echo "slurm-test: $run: $((n_ref - 1)) files identical to remous run's"
}

# munge
if ! munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
    if [ ! -f /etc/munge/munge.key ]; then
        dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 2>/dev/null
        chown munge:munge /etc/munge/munge.key && chmod 400 /etc/munge/munge.key
    fi
    mkdir -p /run/munge /var/log/munge /var/lib/munge
    chown munge:munge /run/munge /var/log/munge /var/lib/munge
    su -s /bin/sh munge -c /usr/sbin/munged || skip "munged does not start"
    MUNGED_STARTED=1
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
wait_for "$JOB" 600
"$REMOUS" sweep status "$SWEEP" || fail "not every run completed"
grep -q "restart 1" "$SWEEP/logs/task-3.out" || fail "task 3 did not run again: $(cat "$SWEEP/logs/task-3.out")"
grep -q "resuming\|resumed" "$SWEEP/logs/task-3.out" "$SWEEP/$LONG/run.json" 2>/dev/null \
    || python3 -c "import json,sys; sys.exit(0 if json.load(open('$SWEEP/$LONG/run.json'))['interruptions'] else 1)" \
    || fail "task 3 did not go on from its checkpoint: $(cat "$SWEEP/logs/task-3.out")"

# the same runs by remous run, compared file by file
while read -r RUN; do
    same_as_run "$SWEEP" "$RUN"
done < "$SWEEP/runs.txt"
echo "slurm-test: job $JOB passed (task 3 requeued and resumed)"

# a run longer than its task's time limit (2 minutes; the warning 30 s before it, or up to a minute
# earlier at Slurm's resolution): the task
# checkpoints and requeues itself until the run completes, unattended
cat > "$WORK/long.toml" <<EOF
[sweep]
version = 1
name = "slurm-limit"
backend = "cpu"

[[group]]
case = "$PWD/cases/janosi_d38.toml"
set = { "numerics.dr_m" = 0.003, "case.t_end_s" = 0.3 }
EOF
LSWEEP="$WORK/limit"
LJOB=$("$REMOUS" sweep "$WORK/long.toml" --out "$LSWEEP" --slurm --time 2 --cpus-per-task 1 --submit)
echo "slurm-test: submitted job $LJOB (one run, a time limit of 2 minutes)"
wait_for "$LJOB" 1800
"$REMOUS" sweep status "$LSWEEP" || fail "the time-limited run did not complete: $(cat "$LSWEEP"/logs/task-0.out)"
grep -q "time limit near; checkpointing and requeueing" "$LSWEEP/logs/task-0.out" \
    || fail "the task never reached its time limit: $(cat "$LSWEEP/logs/task-0.out")"
same_as_run "$LSWEEP" "$(sed -n 1p "$LSWEEP/runs.txt")"
echo "slurm-test: job $LJOB requeued itself $(grep -c 'time limit near' "$LSWEEP/logs/task-0.out") times at its time limit; its files are identical to remous run's"
echo "slurm-test: passed"
cleanup
trap - EXIT
for d in slurmctld slurmd; do
    ! pgrep -x "$d" >/dev/null || fail "$d still running after the test"
done
[ -z "$MUNGED_STARTED" ] || ! pgrep -x munged >/dev/null || fail "munged still running after the test"
echo "slurm-test: every daemon it started has stopped"
rm -rf "$WORK"
