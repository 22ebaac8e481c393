#!/usr/bin/env bash
# A tiny uniform campaign through a real Slurm on this machine, against the
# same campaign run locally with the same seeds (docs/cluster.md):
# 1. installs slurm-wlm and munge if missing (root, Debian 12);
# 2. starts a private munged, slurmctld and slurmd: one node, this host,
#    2 CPUs, everything (key, socket, ports, state, spool, logs) under a temp
#    dir, so a real installation on the machine is neither used nor touched;
# 3. runs the campaign locally, then through Slurm the three ways of
#    docs/cluster.md: in an allocation, each run a job step (salloc -n2 make
#    ... RUNNER='srun --exact -n1 -c1'); each run a job (RUNNER='srun -n1
#    -c1'); the batch script pipelines/slurm-campaign.sbatch, cancelled in the
#    middle and submitted again. Each must give the local campaign's files,
#    tables and counts (tests/support/same-campaign.sh), with its runs as job
#    steps (slurmd's log: as many as runs, 2 at once) or jobs (jobcomp);
# 4. prints the wall times, and the cost of an empty job step and job;
# 5. stops the daemons it started, by their process ids, and removes the
#    temp dir, whatever happened (and prints the daemons' logs on failure).
# Usage: tests/slurm/slurm-test.sh [BUILD] (make -f Makefile.pipeline slurm-test);
# without BUILD, the Makefile's default.
set -euo pipefail
die() { echo "slurm-test: error: $*" >&2; exit 1; }
npassed=0  # the ways through Slurm that passed, for the closing line
passed() { echo "slurm-test: $*"; npassed=$((npassed + 1)); }
[[ $(id -u) -eq 0 ]] || die "run as root: it installs packages and starts munged, slurmctld and slurmd"
[[ $# -le 1 ]] || die "usage: tests/slurm/slurm-test.sh [BUILD]"
# All of it in a PID namespace of its own, this script its init: what Slurm
# signals cannot reach a process outside the test (proctrack/linuxproc kills
# process trees found in /proc), and the kernel ends whatever is left in the
# namespace when the script ends.
if [[ ${VT_SLURM_TEST_NS:-} != 1 ]]; then
    VT_SLURM_TEST_NS=1 unshare --pid --fork --mount-proc --kill-child=TERM "$0" "$@" &
    ns=$!
    # unshare ignores SIGINT and SIGTERM: they go to the script inside, which
    # cleans up; --kill-child=TERM does the same if unshare is killed.
    trap 'kill -TERM $(pgrep -P "$ns") 2>/dev/null || true' INT TERM
    while :; do
        rc=0
        wait "$ns" || rc=$?
        kill -0 "$ns" 2>/dev/null || exit "$rc"
    done
fi
cd "$(dirname "$0")/../.."
# The campaign of tests/cli/campaign_tiny.sh.
vars=(${1:+BUILD="$1"} PRESET=tiny FORCES="0.2 0.5" SEED=5)
mk=(make -s -f Makefile.pipeline "${vars[@]}")
# The flags every run's job step gets: one task on one CPU, and only that CPU
# (--exact), so the two runs of -j2 are two steps side by side.
runner='srun --exact -n1 -c1'
steps_timed=10  # empty job steps and jobs timed, for the overhead

# A Slurm job's variables (the test run inside a real job) would send
# salloc and srun to that job.
for v in $(compgen -v SLURM_); do unset "$v"; done

scripts/install-deps slurm-wlm munge

tmp=$(mktemp -d /tmp/slurm-test.XXXXXX)
export SLURM_CONF=$tmp/etc/slurm.conf
pids=() names=()  # the daemons started, in order
child=            # the process group of the command under way, if any
running() { local s; s=$(ps -o stat= -p "$1" 2>/dev/null) && [[ $s != Z* ]]; }
stop() {  # PID NAME: SIGTERM, 15 s, then SIGKILL
    local pid=$1 name=$2
    running "$pid" || return 0
    kill -TERM "$pid" 2>/dev/null || true
    for _ in $(seq 150); do running "$pid" || break; sleep 0.1; done
    if running "$pid"; then
        echo "slurm-test: $name ($pid) still running 15 s after SIGTERM: SIGKILL" >&2
        kill -KILL "$pid" 2>/dev/null || true
    fi
    wait "$pid" 2>/dev/null || true
}
cleanup() {
    local rc=$? i left
    trap - EXIT INT TERM
    if [[ -n $child ]]; then
        kill -TERM -- -"$child" 2>/dev/null || true
        stop "$child" "the command under way"
    fi
    # Jobs left by a failure: their steps (slurmstepd and the runs) are
    # children of no process here, so slurmctld has to end them.
    if [[ ${#pids[@]} -gt 0 ]] && running "${pids[1]:-0}"; then
        left=$(squeue -h -o %i 2>/dev/null || true)
        if [[ -n $left ]]; then
            scancel $left 2>/dev/null || true
            for _ in $(seq 60); do [[ -z $(squeue -h -o %i 2>/dev/null) ]] && break; sleep 0.5; done
        fi
    fi
    if [[ $rc -ne 0 ]]; then
        echo "slurm-test: $npassed passed, 1 failed" >&2
        for f in "$tmp"/log/*; do
            # A daemon's stderr repeats its log file, but for what came before it.
            [[ -s $f && ! ( $f == *.out && -s ${f%.out}.log ) ]] || continue
            echo "----- $f (last 40 lines)" >&2
            tail -n 40 "$f" >&2
        done
    fi
    for ((i = ${#pids[@]} - 1; i >= 0; i--)); do stop "${pids[i]}" "${names[i]}"; done
    rm -rf "$tmp"
    exit "$rc"
}
trap cleanup EXIT
set -E  # and say which command failed, if one fails unforeseen
trap 'echo "slurm-test: error: line $LINENO: $BASH_COMMAND failed" >&2' ERR
trap 'exit 130' INT
trap 'exit 143' TERM

start() {  # NAME CMD...: a daemon in the foreground of a background job, so $! is its pid
    local name=$1; shift
    "$@" >> "$tmp/log/$name.out" 2>&1 < /dev/null &
    pids+=($!) names+=("$name")
}
wait_for() {  # SECONDS WHAT CMD...: until CMD succeeds, while the daemons run
    local limit=$1 what=$2 i k; shift 2
    for ((i = 0; i < limit * 4; i++)); do
        "$@" > /dev/null 2>&1 && return 0
        for k in "${!pids[@]}"; do running "${pids[k]}" || die "${names[k]} exited while waiting for $what"; done
        sleep 0.25
    done
    die "no $what after $limit s"
}
now() { date +%s.%N; }
timed() {  # VAR LIMIT LOG CMD...: runs CMD in its own process group (timeout's), sets VAR to its wall seconds
    local var=$1 limit=$2 log=$3 t0 rc=0; shift 3
    t0=$(now)
    timeout -k 10 "$limit" "$@" > "$log" 2>&1 < /dev/null &
    child=$!
    wait "$child" || rc=$?
    child=
    printf -v "$var" '%.3f' "$(awk -v a="$t0" -v b="$(now)" 'BEGIN { print b - a }')"
    [[ $rc -ne 124 ]] || { cat "$log" >&2; die "$* did not finish in $limit s"; }
    [[ $rc -eq 0 ]] || { cat "$log" >&2; die "$* failed (exit $rc)"; }
}

# Ports: the first free pair from 16817, away from Slurm's own 6817/6818.
port=16817
while ss -Hltn | awk '{ print $4 }' | grep -qE ":($port|$((port + 1)))\$"; do
    port=$((port + 2))
    [[ $port -lt 16917 ]] || die "no two free TCP ports between 16817 and 16916"
done

mkdir -p "$tmp"/{etc,munge,state,spool,run,log}
chmod 755 "$tmp"  # munged wants its socket's directories open to all (the key stays 0600)
mungekey --create --keyfile="$tmp/munge/munge.key" 2>> "$tmp/log/munged.out" ||
    die "mungekey could not create $tmp/munge/munge.key"
sock=$tmp/munge/munge.socket
# --force: munged will not run as root without it; everything else is private.
start munged munged --foreground --force --key-file="$tmp/munge/munge.key" --socket="$sock" \
    --pid-file="$tmp/run/munged.pid" --seed-file="$tmp/munge/seed" --log-file="$tmp/log/munged.log"
wait_for 20 "munge credential from munged" bash -c "munge -n -S '$sock' | unmunge -S '$sock'"

host=$(hostname -s)
# The node's memory as slurmd measures it: a larger RealMemory would drain it.
mem=$(slurmd -C 2>/dev/null | tr ' ' '\n' | awk -F= '$1 == "RealMemory" { print $2 }')
[[ $mem =~ ^[0-9]+$ ]] || die "slurmd -C gave no RealMemory"
cat > "$SLURM_CONF" <<EOF
# Written by tests/slurm/slurm-test.sh: one node, this host, a private everything.
ClusterName=vibrotemp-test
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$sock
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/run/slurmctld.pid
SlurmdPidFile=$tmp/run/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
SlurmctldDebug=info
# verbose: the steps log each process they signal.
SlurmdDebug=verbose
PlugStackConfig=$tmp/etc/plugstack.conf
# No cgroups in a container: processes tracked by parentage, no binding.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
# CPUs are what steps share; memory is not tracked (CR_CPU), as on a node
# shared by one user's steps.
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
# No slurmdbd: no accounting database; the job steps are counted in slurmd's
# log, the jobs are written by jobcomp/filetxt.
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/filetxt
JobCompLoc=$tmp/log/jobcomp.txt
MpiDefault=none
ReturnToService=2
KillWait=10
# The node as configured here (2 CPUs), whatever slurmd finds.
SlurmdParameters=config_overrides
NodeName=$host NodeAddr=127.0.0.1 CPUs=2 RealMemory=$mem State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
: > "$tmp/etc/plugstack.conf"
start slurmctld slurmctld -D -i -f "$SLURM_CONF"
wait_for 30 "answer from slurmctld (scontrol ping)" bash -c 'scontrol ping | grep -q UP'
start slurmd slurmd -D -N "$host" -f "$SLURM_CONF"
wait_for 60 "idle node $host (sinfo)" bash -c "[[ \$(sinfo -h -n '$host' -o %T) == idle ]]"
echo "slurm-test: Slurm $(sinfo -V | awk '{ print $2 }') up: node $host idle, ports $port and $((port + 1))"

# Built once, before the clocks start; every campaign then finds it done.
"${mk[@]}" build > "$tmp/log/build.out" 2>&1 || { cat "$tmp/log/build.out" >&2; die "the build failed"; }
timed local_s 600 "$tmp/log/local.out" "${mk[@]}" JOBS=2 OUT="$tmp/local" uniform
runs=$(ls "$tmp/local"/base/*.counts "$tmp/local"/probe/*.counts | wc -l)
same_as_local() {  # OUT WAY
    tests/support/same-campaign.sh "$tmp/local" "$1" || die "the campaign $2 differs from the local one"
}
granted() { sed -n 's/^salloc: Granted job allocation \([0-9]*\)$/\1/p' "$1"; }

# 1. Inside an allocation, each run a job step. --kill-command: if the
# allocation is revoked (scancel, time limit), salloc sends SIGTERM to make
# rather than leave it running outside any job.
timed steps_s 900 "$tmp/log/salloc.out" salloc -n2 --immediate=60 --time=15 --kill-command=TERM -- \
    "${mk[@]}" JOBS=2 OUT="$tmp/steps" uniform RUNNER="$runner"
same_as_local "$tmp/steps" "in an allocation"
job=$(granted "$tmp/log/salloc.out")
[[ -n $job ]] || die "no job allocation in salloc's output"
steps=$(grep -o "launch task StepId=$job\.[0-9]*" "$tmp/log/slurmd.log" | sort -u | wc -l)
[[ $steps -ge $runs ]] || die "job $job had $steps job steps for $runs runs: not every run went through srun"
# The most steps running at once, from their starts and ends in slurmd's log:
# 1 would mean the steps waited for each other (srun without --exact or -c).
# A step ends at its task's exit, which slurmstepd logs before it tells srun,
# so before make can start the next run; its "done with job" comes after the
# cleanup, and a loaded machine logged it after the next step's launch (a
# count of 3, session 26).
most=$(awk -v j="$job" '$0 ~ "launch task StepId=" j "\\." { if (++n > m) m = n }
                        $0 ~ "\\[" j "\\.[0-9]+\\] task [0-9]+ \\([0-9]+\\) exited" { n-- }
                        END { print m + 0 }' "$tmp/log/slurmd.log")
[[ $most -eq 2 ]] || die "job $job ran at most $most job steps at once, not 2"
passed "in an allocation (salloc -n2, RUNNER='$runner'): $runs runs as $steps job steps of job $job, 2 at once; tables and counts = local"

# 2. From outside any allocation, each run a job of its own.
jobs_before=$(grep -c ' Name=bash JobState=COMPLETED ' "$tmp/log/jobcomp.txt" || true)
timed jobs_s 900 "$tmp/log/jobs.out" "${mk[@]}" JOBS=2 OUT="$tmp/jobs" uniform RUNNER='srun -n1 -c1'
same_as_local "$tmp/jobs" "of one job a run"
jobs=$(( $(grep -c ' Name=bash JobState=COMPLETED ' "$tmp/log/jobcomp.txt" || true) - jobs_before ))
[[ $jobs -ge $runs ]] || die "$jobs jobs for $runs runs with RUNNER='srun -n1 -c1'"
passed "one job a run (RUNNER='srun -n1 -c1'): $runs runs as $jobs jobs; tables and counts = local"

# 3. The batch script of docs/cluster.md, cancelled once a few runs are done
# and submitted again: it finishes without redoing finished runs. Where runs
# checkpoint (Makefile.pipeline's CHECKPOINT_EVERY), they do so every 5 time
# units of their 30 here, the cancel waits for a run that has made its
# first checkpoint only (a .dem without a .dem.prev: two thirds of it still
# to go), and a run stopped by it must resume from its checkpoints.
ckpt=$(grep -q '^CHECKPOINT_EVERY' Makefile.pipeline && echo 5 || true)
batch=(pipelines/slurm-campaign.sbatch uniform "${vars[@]}" OUT="$tmp/batch" ${ckpt:+CHECKPOINT_EVERY=$ckpt})
three_done() { local c=("$tmp/batch/probe/"*.counts); [[ -e ${c[0]} && ${#c[@]} -ge 3 ]]; }
under_way() {
    local f
    [[ -z $ckpt ]] && return 0
    for f in "$tmp/batch/checkpoints/"*.dem; do [[ -e $f && ! -e $f.prev ]] && return 0; done
    return 1
}
id=$(sbatch --parsable -n2 --time=15 -o "$tmp/log/batch-1.out" "${batch[@]}")
deadline=$((SECONDS + 120)) next=0
until three_done && under_way; do  # polled often, in bash alone: the window is short
    if [[ $SECONDS -ge $next ]]; then
        [[ -n $(squeue -h -j "$id" 2>/dev/null) ]] || die "batch job $id ended before it could be cancelled in the middle"
        [[ $SECONDS -lt $deadline ]] || die "batch job $id: not 3 probe runs done and another under way after 120 s"
        next=$((SECONDS + 1))
    fi
    sleep 0.01
done
scancel "$id"
deadline=$((SECONDS + 60))
until [[ -z $(squeue -h -j "$id" 2>/dev/null) ]]; do
    [[ $SECONDS -lt $deadline ]] || die "batch job $id still in the queue 60 s after scancel"
    sleep 0.1
done
done_before=$(ls "$tmp/batch/probe/"*.counts | wc -l)
[[ ! -e $tmp/batch/report.md && $done_before -lt $((runs - 1)) ]] ||
    die "scancel did not land in the middle of batch job $id ($done_before probe runs done)"
stamp=$(stat -c '%n %Y %i' "$tmp/batch/base/"*.counts "$tmp/batch/probe/"*.counts)
timed batch_s 900 "$tmp/log/sbatch-2.out" sbatch --wait -n2 --time=15 -o "$tmp/log/batch-2.out" "${batch[@]}"
[[ $(stat -c '%n %Y %i' $(echo "$stamp" | awk '{ print $1 }')) == "$stamp" ]] ||
    die "the batch job submitted again redid finished runs"
same_as_local "$tmp/batch" "cancelled and submitted again"
resumed=$(grep -l 'resuming from' "$tmp/batch/logs/"* 2>/dev/null | wc -l || true)
[[ -z $ckpt || $resumed -ge 1 ]] || die "no run stopped by scancel resumed from its checkpoints"
passed "batch script: cancelled after $done_before probe runs, submitted again: finished runs kept, $resumed resumed from checkpoints; tables and counts = local"

# The cost of Slurm alone: an empty job step in an allocation (what each run
# pays in 1 and 3), and an empty job with its step (what each run pays in 2),
# one after the other.
mean_of() {  # VAR CMD...: the mean wall seconds of $steps_timed runs of CMD
    local var=$1 t sum=0 i; shift
    for ((i = 0; i < steps_timed; i++)); do
        timed t 60 "$tmp/log/empty.out" "$@"
        sum=$(awk -v a="$sum" -v b="$t" 'BEGIN { print a + b }')
    done
    printf -v "$var" '%.3f' "$(awk -v a="$sum" -v k="$steps_timed" 'BEGIN { print a / k }')"
}
timed t 120 "$tmp/log/alloc.out" salloc -n1 --no-shell --immediate=60 --time=5
alloc=$(granted "$tmp/log/alloc.out")
[[ -n $alloc ]] || die "no job allocation in the output of salloc --no-shell"
mean_of step_s $runner --jobid="$alloc" true
scancel "$alloc"
mean_of job_s srun -n1 -c1 true
awk -v n="$runs" -v l="$local_s" -v s="$steps_s" -v j="$jobs_s" -v st="$step_s" -v jb="$job_s" 'BEGIN {
    printf "slurm-test: wall time of the tiny campaign (%d runs, -j2): local %.1f s; job steps %.1f s (%+.1f s); jobs %.1f s (%+.1f s)\n", n, l, s, s - l, j, j - l
    printf "slurm-test: one empty job step in an allocation %.3f s; one empty job from outside %.3f s\n", st, jb }'
echo "slurm-test: $npassed passed, 0 failed"
