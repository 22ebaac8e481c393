#!/usr/bin/env bash
# A campaign stopped during a long run resumes it from its checkpoints
# (issue 8; README, "Stopping and resuming a campaign"): the tiny preset with
# a baseline long enough to be stopped in the middle, stopped twice, first by
# SIGTERM to the whole process group (what Ctrl-C does with SIGINT), then by
# SIGTERM to make alone (make passes it to its children only), each time
# after a periodic checkpoint, and run again with the same command:
# - each stop leaves no table of the run, and a pair of checkpoints at the
#   same byte of its stream, further on the second time;
# - the runs that follow resume ("resuming" in the run's log) and simulate
#   fewer steps than a fresh run; over the three pieces, exactly the steps of
#   the uninterrupted run: nothing is simulated twice;
# - the tables are those of the uninterrupted campaign, and the checkpoints
#   are gone once the runs' tables have landed.
# The probe runs, which only have to finish alike in both campaigns, are 5
# time units instead of the preset's 30.
source "$2/tests/support/cli-test.sh" "$@"
build=$(cd "$BIN/.." && pwd)
mk=(make -s -C "$SRC" -f Makefile.pipeline BUILD="$build" PRESET=tiny FORCES=0.5 SEED=5 BASE_DURATION=300
    PROBE_DURATION=5 CHECKPOINT_EVERY=50)
# On a failure, what make and the baseline said, to see why.
fail() {
    echo "FAIL: $*" >&2
    for f in "$scratch"/make-*.out "$scratch"/b/logs/base-r1.log; do [[ ! -e $f ]] || { echo "--- $f" >&2; cat "$f" >&2; }; done
    exit 1
}
key() { sed -n "/^end_header\$/q; s/^$2 //p" "$1" 2>/dev/null || true; }
steps() { sed -n 's/^dem: \([0-9]*\) steps .*/\1/p' "$1"; }  # the steps of each dem summary in a log

a=$scratch/a b=$scratch/b
"${mk[@]}" OUT="$a" plan >/dev/null
"${mk[@]}" OUT="$a" -j2 "$a/t0.tsv" >"$scratch/make-a.out" 2>&1 || fail "the uninterrupted campaign failed"
fresh=$(steps "$a/logs/base-r1.log")
[[ $fresh =~ ^[0-9]+$ ]] || fail "no step count in the uninterrupted baseline's log"

ckpt=$b/checkpoints/base-r1
# stop_when_past BYTES SIGNAL_TARGET: runs the campaign in its own process
# group, waits for a dem checkpoint beyond BYTES, signals, waits for make.
stop_when_past() {
    local past=$1 target=$2 bytes
    setsid "${mk[@]}" OUT="$b" -j2 "$b/t0.tsv" >"$scratch/make-$target.out" 2>&1 &
    local pid=$!
    past_checkpoint() {
        bytes=$(key "$ckpt.dem" stream_bytes)
        [[ -n $bytes && $bytes -gt $past ]]
    }
    await 120 0.01 past_checkpoint || fail "no checkpoint past byte $past came"
    if [[ $target == group ]]; then kill -TERM -- -"$pid"; else kill -TERM "$pid"; fi
    wait "$pid" 2>/dev/null || true
    [[ ! -e $b/base/r1.counts ]] || fail "stopped by SIGTERM ($target), the baseline finished anyway"
    [[ $(key "$ckpt.dem" stream_bytes) == "$(key "$ckpt.cellify" stream_bytes)" ]] ||
        fail "stopped by SIGTERM ($target): dem's and cellify's checkpoints stand at different bytes"
    # make has waited for its children, and they for theirs: the group is
    # empty, but for processes still being torn down.
    group_gone() { ! pgrep -g "$pid" >/dev/null; }
    await 5 0.1 group_gone ||
        fail "stopped by SIGTERM ($target): processes of the campaign are still running: $(ps -o pid,stat,cmd -g "$pid")"
}

"${mk[@]}" OUT="$b" plan >/dev/null
stop_when_past 0 group
first=$(key "$ckpt.dem" stream_bytes)
stop_when_past "$first" make
second=$(key "$ckpt.dem" stream_bytes)
"${mk[@]}" OUT="$b" -j2 "$b/t0.tsv" >"$scratch/make-last.out" 2>&1 || fail "the resumed campaign failed"

log=$b/logs/base-r1.log
[[ $(grep -c '^checkpointed.sh: resuming from ' "$log") == 2 ]] || fail "the baseline was not resumed twice: $(cat "$log")"
pieces=($(steps "$log"))
[[ ${#pieces[@]} == 3 ]] || fail "expected three dem summaries in the baseline's log: $(cat "$log")"
((pieces[2] < fresh)) || fail "the last piece simulated ${pieces[2]} steps, a fresh run $fresh"
((pieces[0] + pieces[1] + pieces[2] == fresh)) ||
    fail "the pieces simulated ${pieces[*]} steps, the uninterrupted run $fresh"
"$SRC/tests/support/same-campaign.sh" "$a" "$b" || fail "the resumed campaign's tables differ"
[[ -z $(find "$b/checkpoints" -type f) ]] || fail "checkpoints left after the campaign: $(ls "$b/checkpoints")"
echo "baseline stopped at byte $first and $second, resumed twice: ${pieces[*]} steps = $fresh of a fresh run; same tables"
