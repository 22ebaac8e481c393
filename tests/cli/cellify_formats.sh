#!/usr/bin/env bash
# Issue 3, test 4 (cellify's part): binary and text input give identical
# counts; a truncated stream is refused (exit 2 and a message) unless
# --allow-truncated, which keeps the complete frames and says so; the grid can
# be overridden and must come from somewhere; --help exits 0, bad options 2.
source "$2/tests/support/cli-test.sh" "$@"
source "$SRC/tests/support/expect.sh"
gen=("$BIN/gen-walkers" --nx 4 --ny 3 --ell 0.5 --walkers 30 --frames 400 --drift-x 0.05
     --amplitude 0.7 --omega 3 --seed 11)
"${gen[@]}" --format binary > "$scratch/w.bin"
"${gen[@]}" --format text > "$scratch/w.txt"
"$BIN/cellify" --blocks 8 "$scratch/w.bin" > "$scratch/bin.counts" 2> /dev/null
"$BIN/cellify" --blocks 8 < "$scratch/w.txt" > "$scratch/txt.counts" 2> /dev/null
strip() { grep -v -e '^# program ' -e '^# command ' -e '^# format ' "$1"; }
diff <(strip "$scratch/bin.counts") <(strip "$scratch/txt.counts") || fail "binary and text counts differ"
[ "$(grep -vc '^#' "$scratch/bin.counts")" = $((1 + 8 * 12)) ] || fail "expected 8 blocks x 12 cells"

# Truncated: the last frame cut in half.
size=$(stat -c %s "$scratch/w.bin")
head -c $((size - 100)) "$scratch/w.bin" > "$scratch/cut.bin"
expect 2 'truncated stream' "$BIN/cellify" "$scratch/cut.bin"
grep -q 'allow-truncated' "$scratch/err" || fail "the truncation message should name --allow-truncated"
expect 0 '399 frames (truncated stream)' "$BIN/cellify" --blocks 8 --allow-truncated "$scratch/cut.bin"
grep -q '^# truncated yes$' "$scratch/out" || fail "truncated counts must say so in the header"
grep -q '^# frames_read 399$' "$scratch/out" || fail "frames_read should be 399"
# The block layout of the complete stream: block_frames from the announced 400 frames.
grep -q '^# block_frames 50$' "$scratch/out" || fail "block_frames should stay 50"
# Every complete block is the same as in the complete stream.
diff <(awk '!/^#/ && $1 < 7' "$scratch/out") <(awk '!/^#/ && $1 < 7' "$scratch/bin.counts") ||
    fail "complete blocks of the truncated stream differ"

# The grid: overrides, and a stream without scene.cells keys.
"$BIN/cellify" --nx 2 --ell 1 --frame lab "$scratch/w.bin" > "$scratch/o.counts" 2> /dev/null
grep -q '^# grid 2 3 1 lab$' "$scratch/o.counts" || fail "overrides not applied"
grep -v '^scene.cells.nx ' "$scratch/w.txt" > "$scratch/nogrid.txt"
expect 2 "no 'scene.cells.nx' line and no --nx" "$BIN/cellify" "$scratch/nogrid.txt"
expect 0 'particle-frames' "$BIN/cellify" --nx 4 "$scratch/nogrid.txt"

expect 2 'not a trajectory stream' "$BIN/cellify" "$scratch/bin.counts"
expect 2 'cannot open' "$BIN/cellify" "$scratch/missing.traj"
expect 2 'not both' "$BIN/cellify" --blocks 4 --block-frames 10 "$scratch/w.bin"
expect 2 'must be >= 1' "$BIN/cellify" --blocks 0 "$scratch/w.bin"
expect 2 'see --help' "$BIN/cellify" --no-such-option "$scratch/w.bin"
expect 2 'frame must be' "$BIN/cellify" --frame moon "$scratch/w.bin"
"$BIN/cellify" --help > "$scratch/help" || fail "cellify --help failed"
grep -q 'Example' "$scratch/help" || fail "--help lacks an example"
grep -q '(=32)' "$scratch/help" || fail "--help lacks the defaults"
"$BIN/gen-walkers" --help > /dev/null || fail "gen-walkers --help failed"
expect 2 'see --help' "$BIN/gen-walkers" --no-such-option
expect 2 'add up to at most 1' "$BIN/gen-walkers" --hop 0.3
echo "cellify formats: ok"
