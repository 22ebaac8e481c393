#!/usr/bin/env bash
# One long campaign run, PRODUCER | CELLIFY with the counts table on standard
# output, made resumable (docs/formats/checkpoint.md; README, "Stopping and
# resuming a campaign"). Both processes checkpoint, to CKPT.dem and
# CKPT.cellify, every EVERY time units of the stream and when stopped by
# SIGINT or SIGTERM (which this script passes on to both, whoever sent it:
# make passes SIGTERM to its own children only).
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
# Exit status: the pipeline's; 3 = stopped, checkpoints kept for the next run.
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

# The pipeline runs in the background so that the trap runs while it does.
stopping=0 traps=0
trap 'stopping=1; traps=$((traps + 1)); kill -TERM %% 2>/dev/null || true' INT TERM
run() {  # run [--resume DEM_CKPT --resume CELLIFY_CKPT]: sets status
    status=3
    [[ $stopping == 0 ]] || return 0  # signalled before the pipeline started
    local dem_resume=() cellify_resume=()
    [[ $# -eq 0 ]] || { dem_resume=("$1" "$2"); cellify_resume=("$3" "$4"); }
    "${producer[@]}" "${dem_resume[@]}" --checkpoint "$ckpt.dem" --checkpoint-every "$every" 2>>"$log" |
        "${counter[@]}" "${cellify_resume[@]}" --checkpoint "$ckpt.cellify" --checkpoint-every "$every" 2>>"$log" &
    local pid=$! before
    while :; do
        before=$traps status=0
        wait "$pid" || status=$?
        [[ $traps == "$before" ]] && break  # not a trapped signal: the pipeline ended
    done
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
