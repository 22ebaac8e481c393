#!/usr/bin/env bash
# A checkpoint that does not belong to the run, or is damaged, is refused
# with exit 2 and a message naming it (docs/formats/checkpoint.md): dem
# resumed with another seed, scene or option, from probe's checkpoint, from
# a truncated or corrupt file or from something that is not a checkpoint;
# cellify resumed with other counting options, on a stream that does not
# continue its checkpoint's (another frame, or a fresh stream with its
# header), on an empty continuation, from a truncated checkpoint; and the
# options that contradict.
source "$2/tests/support/checkpoint-test.sh" "$@"
common=(--no-progress --equilibrate 0.2)
run=("${common[@]}" --duration 1 --seed 3)

# refused WHAT PATTERN COMMAND...: exit 2, one error line matching PATTERN.
refused() {
    local what=$1 pattern=$2 status=0
    shift 2
    "$@" >"$scratch/out" 2>"$scratch/err" </dev/null || status=$?
    [[ $status == 2 ]] || fail "$what: exit $status, expected 2: $(cat "$scratch/err")"
    grep -Eq "$pattern" "$scratch/err" || fail "$what: message '$(cat "$scratch/err")' does not match '$pattern'"
    echo "$what: refused: $(grep error "$scratch/err")"
}

c=$scratch/c.dem
"$BIN/dem" "${run[@]}" --checkpoint "$c" --stop-after 0.4 "$uniform" >"$scratch/part1" 2>/dev/null || [[ $? == 3 ]]
"$BIN/dem" "${run[@]}" --resume "$c" "$uniform" >/dev/null 2>&1 || fail "the checkpoint itself does not resume"

refused "another seed" "^dem: error: $c: the checkpoint of another run .*'seed 3' where this run has 'seed 4'" \
    "$BIN/dem" "${common[@]}" --duration 1 --seed 4 --resume "$c" "$uniform"
refused "another scene" "^dem: error: $c: the checkpoint of another run" "$BIN/dem" "${run[@]}" --resume "$c" "$segregated"
refused "another scene key" "^dem: error: $c: .*scene.friction.mu 0.5' where this run has 'scene.friction.mu 0'" \
    "$BIN/dem" "${run[@]}" --set friction.mu=0 --resume "$c" "$uniform"
refused "another duration" "^dem: error: $c: the checkpoint of another run" \
    "$BIN/dem" "${common[@]}" --duration 2 --seed 3 --resume "$c" "$uniform"
refused "another format" "^dem: error: $c: .*'format binary' where this run has 'format text'" \
    "$BIN/dem" "${common[@]}" --duration 1 --seed 3 --format text --resume "$c" "$uniform"
refused "velocities added" "^dem: error: $c: the checkpoint of another run" \
    "$BIN/dem" "${run[@]}" --velocities --resume "$c" "$uniform"
refused "dem's checkpoint given to probe" "^probe: error: $c: a checkpoint of dem, not of probe" \
    "$BIN/probe" "${run[@]}" --direction 0,1 --cells 5,5 --f-over-mg 0.5 --resume "$c" "$uniform"

size=$(stat -c %s "$c")
for cut in 10 100 $((size / 2)) $((size - 1)); do
    head -c "$cut" "$c" >"$scratch/cut"
    refused "truncated to $cut bytes" "^dem: error: $scratch/cut: (truncated or corrupt checkpoint|not a checkpoint)" \
        "$BIN/dem" "${run[@]}" --resume "$scratch/cut" "$uniform"
done
# One byte changed in the binary part (a position), and one in the text part.
for at in $((size - 100)) 30; do
    cp "$c" "$scratch/corrupt"
    printf 'Z' | dd of="$scratch/corrupt" bs=1 seek="$at" conv=notrunc status=none
    refused "byte $at changed" "^dem: error: $scratch/corrupt: truncated or corrupt checkpoint: its checksum does not match" \
        "$BIN/dem" "${run[@]}" --resume "$scratch/corrupt" "$uniform"
done
refused "a trajectory for a checkpoint" "^dem: error: $scratch/part1: not a checkpoint: expected 'vibrotemp-checkpoint 1'" \
    "$BIN/dem" "${run[@]}" --resume "$scratch/part1" "$uniform"
sed '1s/ 1$/ 2/' "$c" >"$scratch/v2"
refused "a later version" "^dem: error: $scratch/v2: unsupported checkpoint version 2" \
    "$BIN/dem" "${run[@]}" --resume "$scratch/v2" "$uniform"
refused "no such file" "^dem: error: $scratch/none: cannot open" "$BIN/dem" "${run[@]}" --resume "$scratch/none" "$uniform"
refused "--checkpoint-every alone" "^dem: error: --checkpoint-every needs --checkpoint" \
    "$BIN/dem" "${run[@]}" --checkpoint-every 1 "$uniform"
refused "--checkpoint-every 0" "^dem: error: --checkpoint-every must be a time > 0" \
    "$BIN/dem" "${run[@]}" --checkpoint "$scratch/x" --checkpoint-every 0 "$uniform"
refused "negative --stop-after" "^dem: error: --stop-after must be a time >= 0" "$BIN/dem" "${run[@]}" --stop-after -1 "$uniform"

# cellify: a pipeline stopped at 0.4 (both checkpoints at frame 0.4), and a
# dem checkpoint of another frame.
d1=$scratch/d1 k1=$scratch/k1
"$BIN/dem" "${run[@]}" --checkpoint "$d1" --stop-after 0.4 "$uniform" 2>/dev/null |
    "$BIN/cellify" --blocks 4 --checkpoint "$k1" 2>/dev/null || [[ $? == 3 ]]
d2=$scratch/d2
"$BIN/dem" "${run[@]}" --checkpoint "$d2" --stop-after 0.6 "$uniform" >/dev/null 2>&1 || [[ $? == 3 ]]
"$BIN/dem" "${run[@]}" --resume "$d1" "$uniform" 2>/dev/null >"$scratch/rest1"
"$BIN/dem" "${run[@]}" --resume "$d2" "$uniform" 2>/dev/null >"$scratch/rest2"
"$BIN/cellify" --blocks 4 --resume "$k1" "$scratch/rest1" >/dev/null 2>&1 || fail "the cellify checkpoint itself does not resume"

refused "cellify: other blocks" "^cellify: error: $k1: the checkpoint counts with block_frames '[0-9]+', this run with" \
    "$BIN/cellify" --blocks 8 --resume "$k1" "$scratch/rest1"
refused "cellify: another grid" "^cellify: error: $k1: the checkpoint counts with grid '11 13 1 vessel', this run with '5 13 1 vessel'" \
    "$BIN/cellify" --blocks 4 --nx 5 --resume "$k1" "$scratch/rest1"
refused "cellify: the stream of another frame" \
    "^cellify: error: $scratch/rest2: does not continue the stream of $k1: its first frame is at t = " \
    "$BIN/cellify" --blocks 4 --resume "$k1" "$scratch/rest2"
"$BIN/dem" "${run[@]}" "$uniform" 2>/dev/null >"$scratch/fresh"
refused "cellify: a fresh stream, header and all" "^cellify: error: $scratch/fresh: does not continue the stream of $k1" \
    "$BIN/cellify" --blocks 4 --resume "$k1" "$scratch/fresh"
: >"$scratch/empty"
refused "cellify: an empty continuation" "^cellify: error: $scratch/empty: the resumed stream is empty" \
    "$BIN/cellify" --blocks 4 --resume "$k1" --checkpoint "$k1" "$scratch/empty"
[[ ! -e $k1.prev ]] || fail "the refused resume wrote a checkpoint"
refused "cellify: dem's checkpoint" "^cellify: error: $d1: a checkpoint of dem, not of cellify" \
    "$BIN/cellify" --blocks 4 --resume "$d1" "$scratch/rest1"
refused "cellify: --checkpoint with --allow-truncated" "^cellify: error: give --checkpoint or --allow-truncated, not both" \
    "$BIN/cellify" --checkpoint "$scratch/x" --allow-truncated "$scratch/fresh"
head -c "$(($(stat -c %s "$k1") - 3))" "$k1" >"$scratch/kcut"
refused "cellify: a truncated checkpoint" "^cellify: error: $scratch/kcut: truncated or corrupt checkpoint" \
    "$BIN/cellify" --blocks 4 --resume "$scratch/kcut" "$scratch/rest1"
