#!/usr/bin/env bash
# Issue 3, test 1: a hand-written text trajectory (tests/data/cellify-hand.traj,
# worked out in cellify-hand.md: a move out of the grid on the right and one
# through the bottom, a diagonal move, a skipped move, moves made by the
# bottom's motion, positions on cell boundaries) gives the counts table worked
# out by hand, for every particle and for one species. The comparison leaves
# out the program and command lines (they name the build and the command).
source "$2/tests/support/cli-test.sh" "$@"
D=$SRC/tests/data
strip() { grep -v -e '^# program ' -e '^# command ' "$1"; }

"$BIN/cellify" --blocks 2 "$D/cellify-hand.traj" > "$scratch/all.counts" 2> "$scratch/err"
diff <(strip "$scratch/all.counts") "$D/cellify-hand.counts" || fail "counts differ from the golden file"
grep -q '^# program cellify ' "$scratch/all.counts" || fail "no provenance line"
grep -q '^# command .*cellify --blocks 2' "$scratch/all.counts" || fail "no command line"
# 1 of 8 moves skipped: above 1e-4, so a warning; then the summary.
grep -q 'warning: 1 of 8 moves' "$scratch/err" || fail "no skipped-move warning: $(cat "$scratch/err")"
grep -q '4 frames, 12 particle-frames' "$scratch/err" || fail "no summary on stderr: $(cat "$scratch/err")"

# The same from standard input, and with --block-frames instead of --blocks.
"$BIN/cellify" --block-frames 2 - < "$D/cellify-hand.traj" > "$scratch/stdin.counts" 2> /dev/null
diff <(strip "$scratch/stdin.counts") "$D/cellify-hand.counts" || fail "stdin / --block-frames differ"

"$BIN/cellify" --blocks 2 --species b "$D/cellify-hand.traj" > "$scratch/b.counts" 2> /dev/null
diff <(strip "$scratch/b.counts") "$D/cellify-hand-species-b.counts" || fail "species b differs from the golden file"

set +e
"$BIN/cellify" --species c "$D/cellify-hand.traj" > /dev/null 2> "$scratch/err"; rc=$?
set -e
[ "$rc" = 2 ] || fail "unknown species: exit $rc, expected 2"
grep -q "no species 'c'" "$scratch/err" || fail "unknown species message: $(cat "$scratch/err")"
echo "cellify golden: ok"
