#!/usr/bin/env bash
# The applied force is seen: with the force on, the drift of the forced cell
# along e is positive and grows with f, while a cell far away keeps its
# baseline flow within the errors. Frictionless uniform scene (faster),
# fixed seeds; margins of >= 3 sigma on effects of ~5-10 sigma.
# In the sanitizer build the runs are an eighth as long (800 time units cost
# 30 s of core time there, 5 s in Release): the same tools and options,
# sanitized, and the drift and flow must still come out as finite numbers
# with finite errors; the comparisons, which need the full runs' errors, are
# left to the Release build.
source "$2/tests/support/cli-test.sh" "$@"
scene=$SRC/pipelines/scenes/uniform.ini
duration=800
! sanitized || duration=100
common=(--no-progress --set friction.mu=0 --equilibrate 20 --duration $duration)

"$BIN/dem" "${common[@]}" --seed 11 "$scene" 2>/dev/null | "$BIN/cellify" > "$scratch/base.counts" 2>/dev/null
for f in 0.1 0.5; do
    "$BIN/probe" "${common[@]}" --seed 12 --direction 1,0 --cells "6,5" --f-over-mg $f "$scene" 2>/dev/null |
        "$BIN/cellify" > "$scratch/probe-$f.counts" 2>/dev/null
done
"$BIN/einstein" --base "$scratch/base.counts" "$scratch/probe-0.1.counts" "$scratch/probe-0.5.counts" > "$scratch/temps.tsv"
"$BIN/einstein" "$scratch/base.counts" > "$scratch/base.flow"
"$BIN/einstein" "$scratch/probe-0.5.counts" > "$scratch/probe.flow" 2>/dev/null

# Jperp of (6,5) at both forces.
read -r j1 e1 j5 e5 < <(awk -F'\t' '!/^#/ && $1 == 6 && $2 == 5 { v[$3] = $5 " " $6 } END { print v["0.1"], v["0.5"] }' "$scratch/temps.tsv")
echo "Jperp(0.1) = $j1 +- $e1, Jperp(0.5) = $j5 +- $e5"
# finite N VALUES...: exactly N fields, each a finite number
finite() {
    local n=$1
    shift
    awk -v n="$n" 'NF != n { exit 1 } { for (k = 1; k <= NF; k++) if ($k !~ /^-?[0-9.]+(e[-+]?[0-9]+)?$/) exit 1 }' <<< "$*"
}
finite 4 "$j1" "$e1" "$j5" "$e5" || fail "the drift of (6,5) is not finite at both forces: $j1 $e1 $j5 $e5"
far=$(paste <(awk -F'\t' '!/^#/ && $1 == 2 && $2 == 10 { print $4, $5, $6, $7 }' "$scratch/base.flow") \
            <(awk -F'\t' '!/^#/ && $1 == 2 && $2 == 10 { print $4, $5, $6, $7 }' "$scratch/probe.flow"))
finite 8 "$far" || fail "the far cell's flow is not finite in both runs: $far"
if sanitized; then
    echo "probe drift: finite (sanitizer build, $duration time units: the comparisons are the Release build's)"
    exit 0
fi
awk -v j1="$j1" -v e1="$e1" -v j5="$j5" -v e5="$e5" 'BEGIN {
    if (!(j5 > 3 * e5)) { print "FAIL: drift at f/mg = 0.5 not positive beyond 3 sigma"; exit 1 }
    if (!(j1 > -2 * e1)) { print "FAIL: drift at f/mg = 0.1 negative beyond 2 sigma"; exit 1 }
    if (!(j5 - j1 > 3 * sqrt(e1 * e1 + e5 * e5))) { print "FAIL: drift does not grow with f beyond 3 sigma"; exit 1 } }'

# A far cell, (2,10): its flow is unchanged within 4 sigma (two components).
awk '{ dx = $1 - $5; sx = sqrt($2 * $2 + $6 * $6); dy = $3 - $7; sy = sqrt($4 * $4 + $8 * $8);
    printf "far cell (2,10): dJx = %g +- %g, dJy = %g +- %g\n", dx, sx, dy, sy;
    if (dx * dx > 16 * sx * sx || dy * dy > 16 * sy * sy) { print "FAIL: the far cell moved"; exit 1 } }' <<< "$far"
echo "probe drift: ok"
