#!/usr/bin/env bash
# The whole chain through shell pipes on a small, short scene:
# dem -> cellify -> einstein -> probe (two forces) -> cellify -> einstein ->
# extrap -> correct, checking the magic line, the SPEC's columns and the
# flag words of every table, and that nothing is inf.
source "$2/tests/support/cli-test.sh" "$@"
scene=$SRC/pipelines/scenes/uniform.ini
run=(--no-progress --set friction.mu=0 --equilibrate 10 --duration 150)

"$BIN/dem" "${run[@]}" --seed 3 "$scene" 2>/dev/null | "$BIN/cellify" --blocks 16 2>/dev/null |
    tee "$scratch/base.counts" | "$BIN/einstein" - > "$scratch/flow.tsv"
for f in 0.2 0.5; do
    "$BIN/probe" "${run[@]}" --seed 4 --flow "$scratch/flow.tsv" --skip-unresolved --cells "5,4 8,7" --f-over-mg $f \
        "$scene" 2>/dev/null | "$BIN/cellify" --blocks 16 > "$scratch/probe-$f.counts" 2>/dev/null
done
"$BIN/einstein" --base "$scratch/base.counts" "$scratch"/probe-*.counts | "$BIN/extrap" - |
    tee "$scratch/teff.tsv" | "$BIN/correct" --flow "$scratch/flow.tsv" - > "$scratch/t0.tsv"
"$BIN/einstein" --base "$scratch/base.counts" "$scratch"/probe-*.counts > "$scratch/temps.tsv"

check() {  # file kind columns allowed-flags
    local file=$1 kind=$2 columns=$3 flags=$4
    # (awk reads the files itself: `grep | head` would die of SIGPIPE under pipefail)
    [[ $(awk 'NR == 1 { print; exit }' "$file") == "# vibrotemp-$kind 1" ]] || { echo "FAIL: $file: magic line"; exit 1; }
    local found
    found=$(awk '!/^#/ { gsub("\t", " "); print; exit }' "$file")
    [[ $found == "$columns"* ]] || { echo "FAIL: $file: columns '$found', expected '$columns'"; exit 1; }
    grep -q '^# command ' "$file" || { echo "FAIL: $file: no provenance"; exit 1; }
    if grep -v '^#' "$file" | grep -qiw 'inf'; then echo "FAIL: $file has inf"; exit 1; fi
    local rows
    rows=$(grep -v '^#' "$file" | tail -n +2 | wc -l)
    [[ $rows -gt 0 ]] || { echo "FAIL: $file has no rows"; exit 1; }
    [[ -z $flags ]] && { echo "$kind: $rows rows"; return; }  # counts: no flag column
    grep -v '^#' "$file" | awk -F'\t' -v flags=" $flags " -v f="$file" '
        NR == 1 { for (k = 1; k <= NF; k++) { name[k] = $k; if ($k == "flag") fc = k }; next }
        { if (index(flags, " " $fc " ") == 0) { print "FAIL: " f ": unexpected flag " $fc; exit 1 }
          # chi2_dof of a two-point fit is nan by design (docs/analysis.md)
          for (k = 1; k < fc; k++) if ($k == "nan" && $fc == "ok" && name[k] != "chi2_dof") { print "FAIL: " f ": nan with flag ok: " $0; exit 1 } }'
    echo "$kind: $rows rows, flags: $(grep -v '^#' "$file" | awk -F'\t' 'NR == 1 { for (k = 1; k <= NF; k++) if ($k == "flag") fc = k; next } { print $fc }' | sort | uniq -c | tr -s ' ' | tr '\n' ',')"
}
check "$scratch/base.counts" counts "block i j occupancy xp xm yp ym diagonal skipped" ""
check "$scratch/flow.tsv" flow "i j occupancy Jx Jx_err Jy Jy_err Pxout Pyout ex ey Pperp Pperp_err flag" \
    "ok empty flow_unresolved too_few_blocks"
check "$scratch/temps.tsv" temps "i j f_over_mg f Jperp Jperp_err Pperp T T_err flag" \
    "ok empty flow_unresolved drift_unresolved drift_negative too_few_blocks"
check "$scratch/teff.tsv" teff "i j Teff Teff_err slope slope_err chi2_dof n flag" \
    "ok too_few_forces large_error nonpositive_teff poor_fit"
check "$scratch/t0.tsv" t0 "i j Teff Teff_err S denom T0 T0_err flag" \
    "ok too_few_forces large_error nonpositive_teff poor_fit neighbour_missing unstable_denominator negative_denominator flow_unresolved empty"
grep -q '^# summary\.' "$scratch/t0.tsv" || { echo "FAIL: t0 has no summary lines"; exit 1; }
echo "pipeline end to end: ok"
