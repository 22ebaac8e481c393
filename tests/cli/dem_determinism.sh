#!/bin/bash
# dem: the same scene and seed give a byte-identical stream, binary and
# text; another seed gives different frames (SPEC §3: same scene + seed +
# build => byte-identical output). And the frames of six pinned runs of dem
# and probe equal those recorded in tests/data/dem-golden.md5 (issue 7: a
# change made for speed keeps the trajectory bit for bit; one that changes
# it must say why and re-measure docs/physics.md, then record the new
# values here).
source "$2/tests/support/cli-test.sh" "$@"
scene=$SRC/pipelines/scenes/uniform.ini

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
# The pinned runs: both scenes, friction on and off, moving side walls with a
# lid and velocities in the frames, and probe with forced cells (lab frame,
# cells in the grid's corners; the segregated scene); 30 time units each
# (about 37 000 steps and 5 000 list rebuilds). The values were recorded with the engine before the
# vectorised one (f16fd7a), which matches them on SSE2-only and AVX2 builds.
# glibc picks sin and cos by CPU (an FMA variant or not), and the bottom's
# motion goes through them: on a CPU without FMA the check is skipped.
if grep -qw fma /proc/cpuinfo 2>/dev/null; then
    golden=$SRC/tests/data/dem-golden.md5
    pinned() {  # pinned NAME TOOL SCENE ARGS...
        local name=$1 tool=$2 scene=$3; shift 3
        "$BIN/$tool" --no-progress --equilibrate 0 --duration 30 "$@" "$SRC/pipelines/scenes/$scene" \
            >"$scratch/$name" 2>"$scratch/$name.err" || fail "pinned run $name exited $?: $(cat "$scratch/$name.err")"
        local want got
        want=$(awk -v n="$name" '$1 == n { print $2 }' "$golden")
        [ -n "$want" ] || fail "$golden has no line for $name"
        got=$(body "$scratch/$name" | md5sum | cut -d' ' -f1)
        [ "$got" = "$want" ] || fail "pinned run $name: frames md5 $got, recorded $want ($golden)"
    }
    pinned uniform-friction dem uniform.ini
    pinned uniform-frictionless dem uniform.ini --set friction.mu=0
    pinned segregated dem segregated.ini
    pinned moving-walls-lid dem uniform.ini --velocities --set vessel.side_walls=moving --set vessel.lid=30
    pinned probe-lab-edges probe uniform.ini --direction 0.6,0.8 --cells "1,1 5,4 11,1 8,7 1,13 11,13" \
        --f-over-mg 0.5 --set cells.frame=lab
    pinned probe-segregated probe segregated.ini --direction -1,0 --cells "1,1 4,1 7,1 10,1" --f-over-mg 2
else
    echo "no FMA on this CPU: the pinned streams are not compared (glibc's sin and cos may differ in the last bit)"
fi
echo "ok"
