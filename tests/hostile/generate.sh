#!/usr/bin/env bash
# Writes the catalogue's binary and large entries (catalogue.tsv: gen/NAME)
# into OUT_DIR: binary trajectories, garbage, over-long lines and headers.
# Usage: generate.sh OUT_DIR
set -euo pipefail
out=$1
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out"

# le HEX: the bytes of a big-endian hex word, little-endian (the stream's order).
le() {
    local h=$1 bytes="" k
    for ((k = ${#h} - 2; k >= 0; k -= 2)); do bytes+="\\x${h:k:2}"; done
    printf "$bytes"
}
# frame T X1 Y1 X2 Y2: f64 t, f64 y_bottom = 0, then f32 x y of two particles.
frame() { le "$1"; le 0000000000000000; le "$2"; le "$3"; le "$4"; le "$5"; }
# good.traj's five frames, as binary.
frames() {
    local nan_particle=${1:-} nan_time=${2:-}
    frame 0000000000000000 3f000000 3f000000 3fc00000 3f000000
    if [[ $nan_particle == inf ]]; then frame 3fb999999999999a ff800000 3f400000 3fe00000 3f000000
    else frame 3fb999999999999a 3f000000 3f400000 3fe00000 3f000000; fi
    if [[ $nan_particle == nan ]]; then frame 3fc999999999999a 3fa00000 3fa00000 7fc00000 3f000000
    else frame 3fc999999999999a 3fa00000 3fa00000 40200000 3f000000; fi
    if [[ $nan_time == nan ]]; then frame 7ff8000000000000 3fc00000 3fc00000 40200000 3e800000
    else frame 3fd3333333333333 3fc00000 3fc00000 40200000 3e800000; fi
    frame 3fd999999999999a 3f000000 3f000000 3fc00000 3f000000
}
header=$(sed -e 's/^format text$/format binary/' -e '/^end_header$/q' "$here/good.traj")
{ echo "$header"; frames; } >"$out/binary.traj"
{ echo "$header"; frames nan; } >"$out/binary-nan.traj"
{ echo "$header"; frames inf; } >"$out/binary-inf.traj"
{ echo "$header"; frames "" nan; } >"$out/binary-time-nan.traj"
size=$(stat -c %s "$out/binary.traj")
head -c $((size - 32)) "$out/binary.traj" >"$out/binary-cut-frame.traj"
head -c $((size - 12)) "$out/binary.traj" >"$out/binary-cut-mid-frame.traj"
{ cat "$out/binary.traj"; printf 'x'; } >"$out/binary-trailing.traj"
{ echo "$header"; sed '1,/^end_header$/d' "$here/good.traj"; } >"$out/binary-text-body.traj"

# 4 KiB of pseudo-random bytes: a fixed linear congruential sequence (exact
# in awk's doubles), as escapes for one printf.
printf "$(awk 'BEGIN { x = 12345; for (k = 0; k < 4096; k++) {
    x = (x * 69069 + 1) % 4294967296; printf "\\x%02x", int(x / 16777216) } }')" >"$out/garbage.bin"
{ echo "vibrotemp-trajectory 1"; cat "$out/garbage.bin"; } >"$out/magic-garbage.traj"

# A header line of 17 MiB (the reader's limit is 16), and a header of
# 100001 lines without end_header (the limit is 100000).
{ echo "vibrotemp-trajectory 1"; printf 'key '; head -c $((17 << 20)) /dev/zero | tr '\0' a; echo; } >"$out/long-line.traj"
{ echo "vibrotemp-trajectory 1"; seq -f 'key%g value' 100001; } >"$out/long-header.traj"

# Counts whose occupancies, each at the 2^53 bound, add up past a long long:
# 1100 blocks of one cell.
base=$here/../data/einstein-flags-base.counts
{
    sed -n -e '/^# grid /{s/.*/# grid 1 1 1 vessel/;p;d}' -e '/^# blocks /{s/.*/# blocks 1100/;p;d}' \
        -e '/^# block_frames /{s/.*/# block_frames 1/;p;d}' -e '/^#/p' "$base"
    printf 'block\ti\tj\toccupancy\txp\txm\typ\tym\tdiagonal\tskipped\n'
    seq -f '%g	1	1	9007199254740992	0	0	0	0	0	0' 0 1099
} >"$out/occupancy-sum.counts"

# The baseline counts with 200000 scene keys more: two replicas of it are
# compared key by key.
{
    sed -n '1p' "$base"
    seq -f '# scene.key%g value' 200000
    sed '1d' "$base"
} >"$out/many-keys.counts"
