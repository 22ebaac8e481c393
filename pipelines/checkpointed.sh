#!/usr/bin/env bash
# One long campaign run, PRODUCER | CELLIFY with the counts table on standard
# output, made resumable (docs/formats/checkpoint.md; README, "Stopping and
# resuming a campaign"). Both processes checkpoint, to CKPT.dem and
# CKPT.cellify, every EVERY time units of the stream and when stopped by
# SIGINT or SIGTERM (which this script passes on to both, whoever sent it:
# make passes SIGTERM to its own children only). The pipe between them is a
# FIFO, CKPT.fifo, there while they run.
#
# Run again after a stop, it resumes from the latest pair of checkpoints
# (each process keeps its previous one as .prev) that stand at the same byte
# of the same stream. Without such a pair (a SIGKILL that landed between the
# two processes' checkpoints), or when the tools refuse the pair (exit 2:
# another scene, seed or option since), it starts afresh: a table is only
# ever made from one consistent stream. LOG gets both processes' stderr,
# appended across resumes.
#
# Usage: pipelines/checkpointed.sh CKPT LOG EVERY PRODUCER [ARGS...] -- CELLIFY [ARGS...]
# Exit status: the pipeline's (as with pipefail), or 3 once stopped by a
# signal, checkpoints kept for the next run. Linux: it reads /proc.
set -euo pipefail
[[ $# -ge 6 ]] || { echo "checkpointed.sh: error: usage: CKPT LOG EVERY PRODUCER... -- CELLIFY..." >&2; exit 2; }
ckpt=$1 log=$2 every=$3
shift 3
producer=()
while [[ $# -gt 0 && $1 != -- ]]; do producer+=("$1"); shift; done
[[ $# -ge 2 && ${#producer[@]} -gt 0 ]] || { echo "checkpointed.sh: error: no PRODUCER -- CELLIFY" >&2; exit 2; }
shift
counter=("$@")

# One pipeline per run at a time: an earlier one that outlived its make (make
# killed by SIGKILL) would write the same checkpoints and table. The lock is
# held until the last of dem and cellify, which inherit it, has ended; a few
# seconds' wait lets a killed one finish dying.
exec 9>"$ckpt.lock"
if ! flock -w 10 9; then
    echo "checkpointed.sh: error: $ckpt: another run of it is still going (its lock $ckpt.lock is held)" >&2
    exit 1
fi

# A header value of a checkpoint ("" without one); the binary part after
# end_header is not read.
key() { sed -n "/^end_header\$/q; s/^$2 //p" "$1" 2>/dev/null || true; }

# The latest consistent pair, "DEM_CHECKPOINT CELLIFY_CHECKPOINT", or nothing.
pair() {
    local best=-1 d c b
    for d in "$ckpt.dem" "$ckpt.dem.prev"; do
        for c in "$ckpt.cellify" "$ckpt.cellify.prev"; do
            [[ -f $d && -f $c ]] || continue
            b=$(key "$d" stream_bytes)
            [[ $b =~ ^[0-9]+$ && $b == "$(key "$c" stream_bytes)" && -n $(key "$d" fingerprint) &&
               $(key "$d" fingerprint) == "$(key "$c" fingerprint)" ]] || continue
            if ((b > best)); then best=$b; echo "$d $c"; fi
        done
    done | tail -1
}

# The two processes run in the background, joined by a FIFO, so that the
# trap runs while they do, with a pid each. Under trapped signals bash 5.2's
# wait is no guide: it returns 128+n early when one comes (POSIX), but also
# at once when one came between two waits, and -1, the status lost, when the
# process ended meanwhile. So a process has ended only once it is no longer
# this shell's child, and a run that was signalled is stopped (3), whatever
# wait says; without a signal, wait gives the statuses.
stopping=0 pids=()
trap 'stopping=1; signal_pids' INT TERM
# Whether PID is still this shell's child, running or not yet reaped (its
# pid, once reaped, may be another process's).
is_child() {
    local stat
    read -r stat 2>/dev/null <"/proc/$1/stat" || return 1
    stat=${stat##*) }  # after "PID (COMMAND) ": STATE PPID ...
    stat=${stat#* }
    [[ ${stat%% *} == "$$" ]]
}
signal_pids() {
    local p
    for p in "${pids[@]}"; do is_child "$p" && kill -TERM "$p" 2>/dev/null || true; done
}
# ended PID: waits for it to end; sets ended_status (bash keeps the status
# of an ended single-process job for a later wait).
ended() {
    while is_child "$1"; do wait "$1" || true; done
    ended_status=0
    wait "$1" || ended_status=$?
}
run() {  # run [--resume DEM_CKPT --resume CELLIFY_CKPT]: sets status
    status=3
    [[ $stopping == 0 ]] || return 0  # signalled before the pipeline started
    local dem_resume=() cellify_resume=()
    [[ $# -eq 0 ]] || { dem_resume=("$1" "$2"); cellify_resume=("$3" "$4"); }
    rm -f "$ckpt.fifo"
    mkfifo "$ckpt.fifo" 2>/dev/null || {
        echo "checkpointed.sh: error: $ckpt.fifo: cannot make the FIFO between the two processes (a file system without FIFOs?)" >&2
        exit 1
    }
    "${producer[@]}" "${dem_resume[@]}" --checkpoint "$ckpt.dem" --checkpoint-every "$every" >"$ckpt.fifo" 2>>"$log" &
    pids=($!)
    "${counter[@]}" "${cellify_resume[@]}" --checkpoint "$ckpt.cellify" --checkpoint-every "$every" <"$ckpt.fifo" 2>>"$log" &
    pids+=($!)
    [[ $stopping == 0 ]] || signal_pids  # a stop that came while they started
    # The pipeline's status as with pipefail: the counter's, unless it is 0.
    ended "${pids[0]}"
    status=$ended_status
    ended "${pids[1]}"
    ((ended_status == 0)) || status=$ended_status
    [[ $stopping == 0 ]] || status=3
    pids=()
    rm -f "$ckpt.fifo"
}
fresh() {
    rm -f "$ckpt".dem "$ckpt".dem.* "$ckpt".cellify "$ckpt".cellify.*
    run
}

read -r dem_ckpt cellify_ckpt < <(pair) || true
if [[ -n ${dem_ckpt:-} ]]; then
    echo "checkpointed.sh: resuming from $dem_ckpt and $cellify_ckpt (byte $(key "$dem_ckpt" stream_bytes))" >>"$log"
    run --resume "$dem_ckpt" --resume "$cellify_ckpt"
    if [[ $status == 2 && $stopping == 0 ]]; then
        echo "checkpointed.sh: the checkpoints were refused (above): starting afresh" >>"$log"
        fresh
    fi
else
    : >"$log"
    if compgen -G "$ckpt.dem*" >/dev/null || compgen -G "$ckpt.cellify*" >/dev/null; then
        echo "checkpointed.sh: no two checkpoints at the same point of the stream: starting afresh" >>"$log"
    fi
    fresh
fi
exit "$status"
