#!/usr/bin/env bash
# Issue 8, pipes in the campaign: a baseline run whose dem fails after a
# complete stream (only pipefail sees it), or is killed mid-stream (cellify
# sees a truncated stream), fails its make target and leaves no target
# behind, nor the flow table made from it, nor any half-written .tmp file;
# run again with a working dem, the target is made, and it is the table of
# an undisturbed campaign. An einstein that fails after half its table
# leaves no flow table and no flow.tsv.tmp either. (The goal is the flow
# table, which needs the baseline runs only.)
source "$2/tests/support/cli-test.sh" "$@"
build=$(cd "$BIN/.." && pwd)
mk=(make -s -C "$SRC" -f Makefile.pipeline BUILD="$build" PRESET=tiny FORCES=0.2 SEED=5)

mkdir "$scratch/stage"
cat >"$scratch/stage/dem-fails" <<EOF
#!/usr/bin/env bash
# dem, then a failure after its complete stream.
"$BIN/dem" "\$@"
exit 1
EOF
cat >"$scratch/stage/dem-killed" <<EOF
#!/usr/bin/env bash
# dem's first 20000 bytes, then killed.
"$BIN/dem" "\$@" | head -c 20000
kill -KILL \$\$
EOF
cat >"$scratch/stage/einstein-fails" <<EOF
#!/usr/bin/env bash
# einstein's table cut in the middle, then a failure.
"$BIN/einstein" "\$@" | head -c 2000
exit 1
EOF
chmod +x "$scratch/stage/dem-fails" "$scratch/stage/dem-killed" "$scratch/stage/einstein-fails"
# half_written OUT: the .tmp files under OUT, one a line.
half_written() { find "$1" -name '*.tmp'; }

"${mk[@]}" OUT="$scratch/clean" plan >/dev/null
"${mk[@]}" OUT="$scratch/clean" "$scratch/clean/flow.tsv" >/dev/null
for broken in dem-fails dem-killed; do
    out=$scratch/$broken
    target=$out/base/r1.counts
    "${mk[@]}" OUT="$out" plan >/dev/null
    if "${mk[@]}" OUT="$out" DEM="$scratch/stage/$broken" "$out/flow.tsv" >/dev/null 2>&1; then
        fail "$broken: make succeeded"
    fi
    [[ ! -e $target && ! -e $out/flow.tsv ]] || fail "$broken: the failed run left $target or the flow table behind"
    [[ -z $(half_written "$out") ]] || fail "$broken: the failed run left $(half_written "$out")"
    "${mk[@]}" OUT="$out" "$out/flow.tsv" >/dev/null 2>&1 || fail "$broken: make with a working dem failed"
    cmp -s <(grep -v -e '^# command ' -e '^# program ' "$target") \
        <(grep -v -e '^# command ' -e '^# program ' "$scratch/clean/base/r1.counts") ||
        fail "$broken: the table made after the failure differs from an undisturbed one"
    echo "$broken: target failed, nothing left, remade equal to an undisturbed run"
done

out=$scratch/einstein-fails
"${mk[@]}" OUT="$out" plan >/dev/null
if "${mk[@]}" OUT="$out" EINSTEIN="$scratch/stage/einstein-fails" "$out/flow.tsv" >/dev/null 2>&1; then
    fail "einstein-fails: make succeeded"
fi
[[ -e $out/base/r1.counts ]] || fail "einstein-fails: the baseline run was not made"
[[ ! -e $out/flow.tsv && -z $(half_written "$out") ]] ||
    fail "einstein-fails: left the flow table or $(half_written "$out")"
echo "einstein-fails: target failed, no flow table and nothing half-written left"
