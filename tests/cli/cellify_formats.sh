#!/usr/bin/env bash
# Issue 3, test 4 (cellify's part): binary and text input give identical
# counts; a truncated stream is refused (exit 2 and a message) unless
# --allow-truncated, which keeps the complete frames and says so; the grid can
# be overridden and must come from somewhere; --help exits 0, bad options 2.
set -euo pipefail
BIN=$1 SRC=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
# expect CODE PATTERN CMD...: runs CMD, checks its exit status and stderr.
expect() {
    local code=$1 pattern=$2 rc=0
    shift 2
    "$@" > "$tmp/out" 2> "$tmp/err" || rc=$?
    [ "$rc" = "$code" ] || fail "$* exited $rc, expected $code; stderr: $(cat "$tmp/err")"
    grep -q -- "$pattern" "$tmp/err" || fail "$*: stderr lacks '$pattern': $(cat "$tmp/err")"
}
gen=("$BIN/gen-walkers" --nx 4 --ny 3 --ell 0.5 --walkers 30 --frames 400 --drift-x 0.05
     --amplitude 0.7 --omega 3 --seed 11)
"${gen[@]}" --format binary > "$tmp/w.bin"
"${gen[@]}" --format text > "$tmp/w.txt"
"$BIN/cellify" --blocks 8 "$tmp/w.bin" > "$tmp/bin.counts" 2> /dev/null
"$BIN/cellify" --blocks 8 < "$tmp/w.txt" > "$tmp/txt.counts" 2> /dev/null
strip() { grep -v -e '^# program ' -e '^# command ' -e '^# format ' "$1"; }
diff <(strip "$tmp/bin.counts") <(strip "$tmp/txt.counts") || fail "binary and text counts differ"
[ "$(grep -vc '^#' "$tmp/bin.counts")" = $((1 + 8 * 12)) ] || fail "expected 8 blocks x 12 cells"

# Truncated: the last frame cut in half.
size=$(stat -c %s "$tmp/w.bin")
head -c $((size - 100)) "$tmp/w.bin" > "$tmp/cut.bin"
expect 2 'truncated stream' "$BIN/cellify" "$tmp/cut.bin"
grep -q 'allow-truncated' "$tmp/err" || fail "the truncation message should name --allow-truncated"
expect 0 '399 frames (truncated stream)' "$BIN/cellify" --blocks 8 --allow-truncated "$tmp/cut.bin"
grep -q '^# truncated yes$' "$tmp/out" || fail "truncated counts must say so in the header"
grep -q '^# frames_read 399$' "$tmp/out" || fail "frames_read should be 399"
# The block layout of the complete stream: block_frames from the announced 400 frames.
grep -q '^# block_frames 50$' "$tmp/out" || fail "block_frames should stay 50"
# Every complete block is the same as in the complete stream.
diff <(awk '!/^#/ && $1 < 7' "$tmp/out") <(awk '!/^#/ && $1 < 7' "$tmp/bin.counts") ||
    fail "complete blocks of the truncated stream differ"

# The grid: overrides, and a stream without scene.cells keys.
"$BIN/cellify" --nx 2 --ell 1 --frame lab "$tmp/w.bin" > "$tmp/o.counts" 2> /dev/null
grep -q '^# grid 2 3 1 lab$' "$tmp/o.counts" || fail "overrides not applied"
grep -v '^scene.cells.nx ' "$tmp/w.txt" > "$tmp/nogrid.txt"
expect 2 "no 'scene.cells.nx' line and no --nx" "$BIN/cellify" "$tmp/nogrid.txt"
expect 0 'particle-frames' "$BIN/cellify" --nx 4 "$tmp/nogrid.txt"

expect 2 'not a trajectory stream' "$BIN/cellify" "$tmp/bin.counts"
expect 2 'cannot open' "$BIN/cellify" "$tmp/missing.traj"
expect 2 'not both' "$BIN/cellify" --blocks 4 --block-frames 10 "$tmp/w.bin"
expect 2 'must be >= 1' "$BIN/cellify" --blocks 0 "$tmp/w.bin"
expect 2 'see --help' "$BIN/cellify" --no-such-option "$tmp/w.bin"
expect 2 'frame must be' "$BIN/cellify" --frame moon "$tmp/w.bin"
"$BIN/cellify" --help > "$tmp/help" || fail "cellify --help failed"
grep -q 'Example' "$tmp/help" || fail "--help lacks an example"
grep -q '(=32)' "$tmp/help" || fail "--help lacks the defaults"
"$BIN/gen-walkers" --help > /dev/null || fail "gen-walkers --help failed"
expect 2 'see --help' "$BIN/gen-walkers" --no-such-option
expect 2 'add up to at most 1' "$BIN/gen-walkers" --hop 0.3
echo "cellify formats: ok"
