#!/usr/bin/env bash
# Issue 3, test 5: a short uniform dem run piped into cellify and einstein
# gives a counts table on the scene's grid and a flow table with a row for
# every cell, finite values where the flag is ok, nan only with a flag saying
# why, and never inf. Skipped (exit 0, "SKIP") while bin/dem or the scene
# does not exist yet.
source "$2/tests/support/cli-test.sh" "$@"
SCENE=$SRC/pipelines/scenes/uniform.ini
if [ ! -x "$BIN/dem" ] || [ ! -f "$SCENE" ]; then
    echo "SKIP: needs $BIN/dem and $SCENE"
    exit 0
fi
"$BIN/dem" --no-progress --duration 5 --equilibrate 1 "$SCENE" 2> "$scratch/dem.err" |
    "$BIN/cellify" --blocks 8 > "$scratch/run.counts" 2> "$scratch/cellify.err" ||
    fail "dem | cellify failed: $(cat "$scratch/dem.err" "$scratch/cellify.err")"
grep -q '^# grid 11 13 1 vessel$' "$scratch/run.counts" || fail "the grid should come from the scene"
grep -q '^# scene.cells.region ' "$scratch/run.counts" || fail "the scene should be carried over"
grep -q '^# program dem ' "$scratch/run.counts" || fail "dem's provenance should be carried over"
grep -q 'particle-frames/s' "$scratch/cellify.err" || fail "cellify's summary: $(cat "$scratch/cellify.err")"
"$BIN/einstein" "$scratch/run.counts" > "$scratch/run.flow"
awk -F'\t' '
    /^#/ {next}
    !n {for (k = 1; k <= NF; k++) c[$k] = k; n = 1; next}
    {
        rows++; f = $c["flag"]
        if (f != "ok" && f != "empty" && f != "flow_unresolved" && f != "too_few_blocks") {print "unknown flag " f; bad = 1}
        for (k = 3; k < NF; k++) {
            v = tolower($k)
            if (v ~ /inf/) {print "inf in row " rows; bad = 1}
            if (f == "ok" && v == "nan") {print "nan with flag ok in row " rows; bad = 1}
        }
        if (f == "empty" && $c["occupancy"] != 0) {print "empty with occupancy"; bad = 1}
        if (f != "empty" && $c["Jx"] == "nan") {print "J nan without the flag empty"; bad = 1}
    }
    END {if (rows != 11 * 13) {print rows " rows, expected 143"; bad = 1}; exit bad}' "$scratch/run.flow" ||
    fail "flow table of the dem run is not clean"
echo "dem | cellify | einstein: $(grep -v '^#' "$scratch/run.flow" | awk -F'\t' 'NR > 1 {n[$NF]++} END {for (f in n) printf "%s %d  ", f, n[f]}')"
