#!/usr/bin/env bash
# A whole campaign through Makefile.pipeline at the tiny preset:
# 1. every table, figure and the report exist, the tables have the SPEC's columns;
# 2. make -j2 and make -j1 of the same seeds give identical tables;
# 3. a campaign killed in the middle and run again finishes without redoing
#    finished runs, without a corrupt file, and with the same tables.
# The probe runs are 10 time units instead of the preset's 30: none of this
# depends on their length (the baseline, which decides which cells have a
# flow direction, keeps the preset's 40), and they were two thirds of the
# test's time.
source "$2/tests/support/cli-test.sh" "$@"
build=$(cd "$BIN/.." && pwd)
mk=(make -s -C "$SRC" -f Makefile.pipeline BUILD="$build" PRESET=tiny FORCES="0.2 0.5" PROBE_DURATION=10 SEED=5)
tables=(flow.tsv temps.tsv teff.tsv t0.tsv)

campaign() {  # OUT, then make flags
    local out=$1; shift
    "${mk[@]}" OUT="$out" plan > /dev/null
    "${mk[@]}" OUT="$out" "$@" "$out/report.md" > /dev/null
}
same() { "$SRC/tests/support/same-campaign.sh" "$@"; }  # the tables but for paths and command lines

campaign "$scratch/a" -j2
for t in "${tables[@]}"; do [[ -s $scratch/a/$t ]] || fail "no $t"; done
awk '!/^#/ { print; exit }' "$scratch/a/flow.tsv" | tr '\t' ' ' |
    grep -qx 'i j occupancy Jx Jx_err Jy Jy_err Pxout Pyout ex ey Pperp Pperp_err flag' || fail "flow columns"
awk '!/^#/ { print; exit }' "$scratch/a/temps.tsv" | tr '\t' ' ' |
    grep -qx 'i j f_over_mg f Jperp Jperp_err Pperp T T_err flag' || fail "temps columns"
awk '!/^#/ { print; exit }' "$scratch/a/teff.tsv" | tr '\t' ' ' |
    grep -qx 'i j Teff Teff_err slope slope_err chi2_dof n flag' || fail "teff columns"
awk '!/^#/ { print; exit }' "$scratch/a/t0.tsv" | tr '\t' ' ' |
    grep -q '^i j Teff Teff_err S denom T0 T0_err flag' || fail "t0 columns"
for fig in flow tf teff t0; do
    f=$scratch/a/fig/$fig.png
    [[ $(head -c 8 "$f" | od -An -tx1 | tr -d ' \n') == 89504e470d0a1a0a ]] || fail "$fig.png is not a PNG"
done
grep -q 'T0' "$scratch/a/report.md" || fail "report has no T0"
if grep -qiw inf "$scratch/a"/*.tsv; then fail "inf in a table"; fi
echo "campaign -j2: tables, figures and report present"

campaign "$scratch/b" -j1
same "$scratch/a" "$scratch/b" || fail "-j1 and -j2 differ"
echo "campaign -j1 = -j2"

# Kill once the baseline and a few probe runs are done, then finish. Every
# run finished before the kill is kept, also one whose recipe make had not
# yet seen end (.PRECIOUS in Makefile.pipeline; without it make deletes the
# table, whose time stamp changed, and the run is done again).
"${mk[@]}" OUT="$scratch/c" plan > /dev/null
setsid "${mk[@]}" OUT="$scratch/c" -j1 "$scratch/c/report.md" > /dev/null 2>&1 &  # its own process group
pid=$!
# The poll is tight so that the kill often lands in that window: with the
# table not precious, 8 kills in 10 at a poll of 0.5 ms lost it.
three_probes() {
    seen=("$scratch/c/probe/"*.counts)
    [[ -e ${seen[0]} ]] || seen=()
    ((${#seen[@]} >= 3))
}
await 60 0.001 three_probes || true  # else the checks below say what went wrong
kill -TERM -- -"$pid"
wait "$pid" 2>/dev/null || true
((${#seen[@]} >= 3)) || fail "3 probe runs did not finish within a minute"
for f in "${seen[@]}"; do [[ -e $f ]] || fail "${f##*/}, finished before the kill, was deleted"; done
done_before=$(ls "$scratch/c/probe/"*.counts | wc -l)
[[ ! -e $scratch/c/report.md ]] || fail "the kill did not land mid-campaign ($done_before runs done)"
stamp=$(stat -c '%n %Y %i' "$scratch/c/base/"*.counts "$scratch/c/probe/"*.counts)
campaign "$scratch/c" -j2
[[ $(stat -c '%n %Y %i' $(echo "$stamp" | awk '{ print $1 }')) == "$stamp" ]] || fail "finished runs were redone"
[[ -z $(find "$scratch/c" -name '*.tmp') ]] || fail "a .tmp file was left"
same "$scratch/a" "$scratch/c" || fail "the resumed campaign differs"
echo "campaign killed after $done_before probe runs and resumed: same tables, nothing redone"
