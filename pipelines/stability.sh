#!/usr/bin/env bash
# The stability campaign: stiff and extreme scenes, each run through the
# chain as far as it goes. Writes OUT/stability.tsv (one row per case: what
# was expected, what happened, the message or the flags, conservation
# figures) and OUT/stability.md; exits 1 if a case did not end as expected
# or any output holds an inf.
# Usage: pipelines/stability.sh BIN OUT DURATION
set -uo pipefail
bin=$1 out=$2 duration=$3
uniform=pipelines/scenes/uniform.ini segregated=pipelines/scenes/segregated.ini
w=$out/stability
mkdir -p "$w"
rows=$w/rows.tsv
printf 'case\texpected\toutcome\tdetail\n' > "$rows"
status=0

# run CASE EXPECTED SCENE [--set ...]: dem | cellify | einstein; the outcome is
# ran (with the flow flags), refused (exit 2) or aborted (exit 1), with the message.
run() {
    local name=$1 expected=$2 scene=$3; shift 3
    local outcome detail
    "$bin/dem" --no-progress --equilibrate 0.5 --duration "${CASE_DURATION:-$duration}" "$@" "$scene" 2> "$w/$name.err" |
        "$bin/cellify" --blocks 8 2>> "$w/$name.err" | "$bin/einstein" - > "$w/$name.flow" 2>> "$w/$name.err"
    local rcs=("${PIPESTATUS[@]}")
    if [[ ${rcs[0]} -eq 2 ]]; then outcome=refused
    elif [[ ${rcs[0]} -ne 0 ]]; then outcome=aborted
    elif [[ ${rcs[1]} -ne 0 || ${rcs[2]} -ne 0 ]]; then outcome=failed
    else outcome=ran; fi
    if [[ $outcome == ran ]]; then
        detail="flow flags: $(awk -F'\t' '!/^#/ && $1 != "i" { n[$14]++ } END { for (f in n) printf "%s %d; ", f, n[f] }' "$w/$name.flow")"
        detail+=" $(grep -h '^dem: ' "$w/$name.err" | sed 's/.*largest overlap/largest overlap/')"
    else
        detail=$(grep -h -m1 ': error: ' "$w/$name.err" | cut -c1-240)
    fi
    record "$name" "$expected" "$outcome" "$detail"
}

# calib CASE EXPECTED SCENE [--set ...]: dem --calibrate, e and t_c measured against analytic.
calib() {
    local name=$1 expected=$2 scene=$3; shift 3
    local rc=0 outcome detail
    "$bin/dem" --calibrate "$@" "$scene" > "$w/$name.cal" 2> "$w/$name.err" || rc=$?
    case $rc in 0) outcome=ran ;; 2) outcome=refused ;; *) outcome=aborted ;; esac
    if [[ $outcome == ran ]]; then
        detail=$(awk -F'\t' '!/^#/ && $1 != "contact" {
            de = ($5 > 0) ? ($7 - $5) / $5 : $7
            printf "%s: e %.5g (measured %.5g, %+.2g%%), t_c %s (measured %s); ", $1, $5, $7, 100 * de, $6, $9 }' "$w/$name.cal")
    else
        detail=$(grep -h -m1 ': error: ' "$w/$name.err" | cut -c1-240)
    fi
    record "$name" "$expected" "$outcome" "$detail"
}

record() {
    printf '%s\t%s\t%s\t%s\n' "$1" "$2" "$3" "$4" >> "$rows"
    [[ $2 == "$3" ]] || { echo "stability: case $1: expected $2, got $3: $4" >&2; status=1; }
}

# Probe at extreme forces: f/mg = 0.01 (drift unresolved) and 5 (nonlinear).
forces() {
    local base=$w/forces-base.counts rc=0
    "$bin/dem" --no-progress --set friction.mu=0 --equilibrate 0.5 --duration "$duration" --seed 21 "$uniform" 2>/dev/null |
        "$bin/cellify" --blocks 8 > "$base" 2>/dev/null
    local probes=()
    for f in 0.01 1 2 5; do
        "$bin/probe" --no-progress --set friction.mu=0 --equilibrate 0.5 --duration "$duration" --seed 22 \
            --direction 1,0 --cells "6,5" --f-over-mg $f "$uniform" 2>/dev/null |
            "$bin/cellify" --blocks 8 > "$w/forces-$f.counts" 2>/dev/null || rc=1
        probes+=("$w/forces-$f.counts")
    done
    "$bin/einstein" --base "$base" "${probes[@]}" > "$w/forces.temps" 2>/dev/null || rc=1
    "$bin/extrap" --min-p-value 0 "$w/forces.temps" > "$w/forces.teff" 2>/dev/null || rc=1
    local detail
    detail=$(awk -F'\t' '!/^#/ && $1 != "i" { printf "f/mg %s: T %s +- %s (%s); ", $3, $8, $9, $10 }' "$w/forces.temps")
    detail+=$(awk -F'\t' '!/^#/ && $1 != "i" { printf "fit over f/mg 1-5: chi2/dof %s (%s)", $7, $9 }' "$w/forces.teff")
    record forces_0.01_to_5 ran "$([[ $rc -eq 0 ]] && echo ran || echo failed)" "$detail"
}

calib stiff_k_x1000 ran "$uniform" --set contact.k=3000000
calib dt_too_large refused "$uniform" --set run.steps_per_contact=5
calib elastic_e_to_1 ran "$uniform" --set contact.eta=0
calib overdamped_eta_200 ran "$uniform" --set contact.eta=200
calib stiffness_ratio_100 ran "$segregated" --set species.hard.k=320000
# (k x 1000: dt is 30 times shorter, so a shorter run)
CASE_DURATION=$(awk -v d="$duration" 'BEGIN { print d / 30 }') run stiff_k_x1000_bed ran "$uniform" --set contact.k=3000000
run overdamped_bed ran "$uniform" --set contact.eta=200
run weak_gamma_0.5 ran "$uniform" --set drive.amplitude=1.2747
run violent_gamma_6 ran "$uniform" --set drive.omega=11.963
run dense_400 ran "$uniform" --set particles.count=400
run single_disk ran "$uniform" --set particles.count=1
CASE_DURATION=$(awk -v d="$duration" 'BEGIN { print d / 10 }') run stiffness_ratio_100_bed ran "$segregated" --set species.hard.k=320000
# A species 100 times softer instead sinks two diameters into the bottom: the model's limit, caught.
run soft_species_k_32 aborted "$segregated" --set species.hard.k=32
forces

if grep -qiw inf "$w"/*.flow "$w"/*.temps "$w"/*.teff "$w"/*.cal 2>/dev/null; then
    echo "stability: error: an output holds inf" >&2; status=1
fi
mv "$rows" "$out/stability.tsv"
{
    echo "# Stability: stiff and extreme cases"
    echo
    echo "Each case runs through dem (or dem --calibrate) -> cellify -> einstein as far as it goes"
    echo "(simulated time $duration per run). 'refused' is an exit 2 with the message shown, 'aborted'"
    echo "an exit 1; 'ran' lists the flags of the flow table. No case may crash, print inf or a"
    echo "silent wrong number."
    echo
    echo "| case | expected | outcome | detail |"
    echo "| --- | --- | --- | --- |"
    awk -F'\t' 'NR > 1 { gsub(/\|/, "/", $4); printf "| %s | %s | %s | %s |\n", $1, $2, $3, $4 }' "$out/stability.tsv"
    echo
    echo "What to conclude: a step coarser than 10 per contact is refused; stiff springs, e -> 1,"
    echo "overdamped contacts, weak and violent shaking, a dense bed, a single disk and a 100:1"
    echo "stiffness ratio all run, with the automatic step (a species 100 times softer sinks two"
    echo "diameters into the bottom and the run stops with the overlap message); cells a weak drive does not move are"
    echo "flagged flow_unresolved, empty cells empty; at f/mg = 0.01 the drift is unresolved and"
    echo "flagged, and up to f/mg = 5 T(f) bends away from a line (chi2/dof of the fit)."
} > "$out/stability.md.tmp"
mv "$out/stability.md.tmp" "$out/stability.md"
exit $status
