#!/bin/bash
# A dem stream damaged in each way SPEC §5 names is refused by a reader
# (cellify) with exit 2 and a message naming the problem: bad magic, an
# unknown major version, a malformed header line, a header missing a
# required key, a truncated body (binary and text); the truncated body is
# accepted with --allow-truncated, keeping the complete frames.
source "$2/tests/support/cli-test.sh" "$@"
scene=$SRC/pipelines/scenes/uniform.ini
[ -x "$BIN/cellify" ] || fail "no $BIN/cellify to read the streams with"

# expect CODE PATTERN FILE [OPTIONS]: cellify OPTIONS FILE exits CODE and, for 2, names PATTERN.
expect() {
    local code=$1 pattern=$2 file=$3 rc=0
    shift 3
    "$BIN/cellify" --blocks 2 "$@" "$file" >"$scratch/out" 2>"$scratch/err" || rc=$?
    [ "$rc" -eq "$code" ] || fail "cellify $* $(basename "$file"): exit $rc, expected $code (stderr: $(cat "$scratch/err"))"
    grep -qF -- "$pattern" "$scratch/err" || fail "$(basename "$file"): stderr does not say '$pattern': $(cat "$scratch/err")"
}

# A short stream of the paper scene, 100 disks, in both formats.
for format in binary text; do
    "$BIN/dem" --no-progress --format $format --equilibrate 0.2 --duration 0.15 "$scene" >"$scratch/s.$format" 2>/dev/null
    expect 0 "" "$scratch/s.$format"
done
frames=$(grep -a '^frames ' "$scratch/s.text" | cut -d' ' -f2)
[ "$frames" -ge 10 ] || fail "expected at least 10 frames, the header says $frames"

for format in binary text; do
    s=$scratch/s.$format
    # Bad magic.
    sed '1s/.*/vibrotemp-counts 1/' "$s" >"$scratch/magic"
    expect 2 "not a trajectory stream" "$scratch/magic"
    # Unknown major version.
    sed '1s/.*/vibrotemp-trajectory 2/' "$s" >"$scratch/version"
    expect 2 "unsupported trajectory version 2" "$scratch/version"
    # A malformed header line (a key without a value), named by its line.
    line=$(grep -an '^sample_dt ' "$s" | cut -d: -f1)
    sed "${line}s/.*/sample_dt/" "$s" >"$scratch/malformed"
    expect 2 ":$line: malformed header line" "$scratch/malformed"
    # A header missing a required key.
    for key in particles frames sample_dt particle_fields; do
        sed "/^$key /d" "$s" >"$scratch/missing"
        expect 2 "'$key'" "$scratch/missing"
    done
done

# A truncated body: half of the last frame gone, and the last frame gone.
size=$(stat -c %s "$scratch/s.binary")
frame=$((16 + 4 * 2 * 100))
head -c $((size - frame / 2)) "$scratch/s.binary" >"$scratch/cut.binary"
head -c $((size - frame)) "$scratch/s.binary" >"$scratch/short.binary"
head -n -1 "$scratch/s.text" >"$scratch/short.text"
head -c -40 "$scratch/s.text" >"$scratch/cut.text"
for f in cut.binary short.binary cut.text short.text; do
    expect 2 "truncated stream" "$scratch/$f"
    grep -q "after $((frames - 1)) of $frames frames" "$scratch/err" || fail "$f: the message should say how far it got: $(cat "$scratch/err")"
    expect 0 "" "$scratch/$f" --allow-truncated
    grep -q '^# truncated yes$' "$scratch/out" || fail "$f: --allow-truncated output does not say 'truncated yes'"
done
echo "ok"
