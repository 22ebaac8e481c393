#!/bin/bash
# dem: the same scene and seed give a byte-identical stream, binary and
# text; another seed gives different frames (SPEC §3: same scene + seed +
# build => byte-identical output).
set -euo pipefail
BIN=$1 SRC=$2
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
scene=$SRC/pipelines/scenes/uniform.ini
fail() { echo "FAIL: $*" >&2; exit 1; }

# The stream after its header, from the byte after "end_header\n".
body() {
    local off
    off=$(grep -abo '^end_header$' "$1" | head -1 | cut -d: -f1)
    [ -n "$off" ] || fail "$1 has no end_header line"
    tail -c +$((off + 12)) "$1"
}

run() {  # run NAME ARGS...: stream to NAME, stderr to NAME.err, exit code checked
    local out=$1; shift
    "$BIN/dem" --no-progress --equilibrate 0.5 --duration 0.5 "$@" "$scene" >"$scratch/$out" 2>"$scratch/$out.err" ||
        fail "dem $* exited $?: $(cat "$scratch/$out.err")"
    grep -q '^dem: .* steps .* frames, .* steps/s' "$scratch/$out.err" || fail "no summary line on stderr: $(cat "$scratch/$out.err")"
}

for format in binary text; do
    run a.$format --format $format --seed 3
    run b.$format --format $format --seed 3
    cmp "$scratch/a.$format" "$scratch/b.$format" || fail "$format: seed 3 twice gave different streams"
    run c.$format --format $format --seed 4
    body "$scratch/a.$format" >"$scratch/a.$format.body"
    body "$scratch/c.$format" >"$scratch/c.$format.body"
    [ -s "$scratch/a.$format.body" ] || fail "$format: empty body"
    if cmp -s "$scratch/a.$format.body" "$scratch/c.$format.body"; then
        fail "$format: seeds 3 and 4 gave the same frames"
    fi
    # The header says which seed.
    grep -aq '^seed 3$' "$scratch/a.$format" || fail "$format: no 'seed 3' header line"
    grep -aq '^seed 4$' "$scratch/c.$format" || fail "$format: no 'seed 4' header line"
done

# The seed in the scene and --seed are the same thing.
run d.binary --set run.seed=3
run e.binary --seed 3
body "$scratch/d.binary" >"$scratch/d.body"
body "$scratch/e.binary" >"$scratch/e.body"
cmp "$scratch/d.body" "$scratch/e.body" || fail "--set run.seed=3 and --seed 3 gave different frames"
echo "ok"
