#!/bin/bash
# dem --format text and the binary stream of the same seed carry the same
# numbers: each binary frame is decoded with od (f64 t, y_bottom; f32 per
# particle x y vx vy) and compared with the text line. t and y_bottom are
# doubles printed to round-trip, so they must be equal; od prints an f32 in
# its shortest round-trip form and dem with 9 digits, so the two texts of one
# f32 agree within half an f32 ulp (<= 2^-24 relative) plus the 9-digit
# rounding: 1e-7 relative. (tests/unit/test_trajectory.cpp compares the
# bits exactly.)
source "$2/tests/support/cli-test.sh" "$@"
scene=$SRC/pipelines/scenes/uniform.ini

args=(--no-progress --seed 5 --velocities --equilibrate 1 --duration 0.05)
"$BIN/dem" "${args[@]}" "$scene" >"$scratch/s.bin" 2>/dev/null
"$BIN/dem" "${args[@]}" --format text "$scene" >"$scratch/s.txt" 2>/dev/null

# The headers differ in the format line only (the command lines differ too).
strip() { sed -n '1,/^end_header$/p' "$1" | grep -av -e '^format ' -e '^command '; }
diff <(strip "$scratch/s.bin") <(strip "$scratch/s.txt") || fail "the headers differ"
particles=$(grep -a '^particles ' "$scratch/s.txt" | cut -d' ' -f2)
frames=$(grep -a '^frames ' "$scratch/s.txt" | cut -d' ' -f2)
[ "$particles" = 100 ] && [ "$frames" -ge 5 ] || fail "unexpected header: $particles particles, $frames frames"
sed '1,/^end_header$/d' "$scratch/s.txt" >"$scratch/body.txt"
[ "$(wc -l <"$scratch/body.txt")" = "$frames" ] || fail "the text body does not have $frames lines"

off=$(grep -abo '^end_header$' "$scratch/s.bin" | head -1 | cut -d: -f1)
start=$((off + 11))
frame_bytes=$((16 + 4 * 4 * particles))
[ "$(stat -c %s "$scratch/s.bin")" = $((start + frames * frame_bytes)) ] || fail "the binary body is not $frames frames"
for ((f = 0; f < frames; f++)); do
    at=$((start + f * frame_bytes))
    {
        od -A n -v -j $at -N 16 -t f8 "$scratch/s.bin"
        od -A n -v -j $((at + 16)) -N $((frame_bytes - 16)) -t f4 "$scratch/s.bin"
    } | tr -s ' \n' '\n\n' | sed '/^$/d' >"$scratch/bin.values"
    sed -n "$((f + 1))p" "$scratch/body.txt" | tr ' ' '\n' >"$scratch/txt.values"
    paste "$scratch/bin.values" "$scratch/txt.values" | awk -v f=$f '
        NF != 2 { print "frame " f ": value counts differ"; bad = 1; exit }
        NR <= 2 && $1 + 0 != $2 + 0 { print "frame " f ": t or y_bottom differ: " $1 " vs " $2; bad = 1 }
        NR > 2 { d = $1 - $2; m = ($2 < 0 ? -$2 : $2); if ((d < 0 ? -d : d) > 1e-7 * m + 1e-37) { print "frame " f " value " NR - 2 ": " $1 " vs " $2; bad = 1 } }
        END { if (NR != 2 + 4 * 100) { print "frame " f ": " NR " values"; bad = 1 } exit bad }' ||
        fail "binary and text differ"
done
echo "ok: $frames frames compared"
