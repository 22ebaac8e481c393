#!/usr/bin/env bash
# pipelines/figures.sh and pipelines/report.sh on a campaign directory:
# (1) a tiny real campaign of the segregated scene (a short baseline, two
#     cells probed at two forces, a text snapshot), every tool in its place:
#     every figure is a PNG, the report has its sections, counts its runs and
#     steps, and prints no nan or inf (most values of so short a run are nan);
# (2) the same directory with hand-set values whose report is known exactly:
#     a flow up in the centre column and down at the edges, a summary whose
#     CV(T0) is below CV(Teff) by 3.7 sigma, one cell with finite Teff and T0;
#     without a snapshot, figures.sh makes the other four figures only, and
#     with names the figures named only (as Makefile.pipeline asks, one each);
# (3) refusals: a missing table, an unknown figure, a wrong number of arguments.
source "$2/tests/support/cli-test.sh" "$@"
S=$SRC/pipelines/scenes/segregated.ini
FIGS="flow tf teff t0"

is_png() {  # the 8-byte PNG signature
    [[ -s $1 ]] || fail "$1: missing or empty"
    [[ $(head -c 8 "$1" | od -An -tx1 | tr -d ' \n') == 89504e470d0a1a0a ]] || fail "$1: not a PNG"
}
has() { grep -qF -- "$2" "$1" || fail "$1: no line with '$2'"; }

# (1) the tiny campaign: short runs, short equilibration
O=$scratch/out
mkdir -p "$O/logs"
run="--no-progress --duration 20 --equilibrate 5"
"$BIN/dem" $run "$S" 2> "$O/logs/base-r1.log" | "$BIN/cellify" 2>> "$O/logs/base-r1.log" > "$O/base-r1.counts"
"$BIN/einstein" "$O/base-r1.counts" > "$O/flow.tsv" 2> /dev/null
# so short a baseline resolves almost no flow direction: force along x
for f in 0.2 0.5; do
    log=$O/logs/probe-g1_f${f}_r1.log
    "$BIN/probe" $run --seed 3 --direction 1,0 --cells "4,4 8,4" --f-over-mg $f "$S" 2> "$log" |
        "$BIN/cellify" 2>> "$log" > "$O/probe-g1_f${f}_r1.counts"
done
"$BIN/einstein" --base "$O/base-r1.counts" "$O"/probe-*.counts > "$O/temps.tsv" 2> /dev/null
"$BIN/extrap" "$O/temps.tsv" > "$O/teff.tsv" 2> /dev/null
"$BIN/correct" --flow "$O/flow.tsv" "$O/teff.tsv" > "$O/t0.tsv" 2> /dev/null
"$BIN/dem" --no-progress --format text --duration 0.1 --equilibrate 5 "$S" > "$O/snapshot.traj" 2> "$O/logs/snapshot-r1.log"

bash "$SRC/pipelines/figures.sh" "$O" 2> "$scratch/fig.err" || { rc=$?; cat "$scratch/fig.err" >&2; fail "figures.sh exit $rc"; }
for f in $FIGS snapshot; do is_png "$O/fig/$f.png"; done
[[ -z $(find "$O/fig" -name '*.tmp') ]] || fail "figures.sh left a temporary file"
bash "$SRC/pipelines/report.sh" "$O" "$S" > "$O/report.md"
R=$O/report.md
for s in "# Campaign report: segregated" "## Summary" "## Flow direction" "## Scene" "## Runs and wall time" \
         "## Teff and T0 per cell" "## Cells left out" "## Figures"; do
    has "$R" "$s"
done
for f in $FIGS snapshot; do has "$R" "(fig/$f.png)"; done
! grep -qiwE 'nan|inf' "$R" || fail "$R: a nan or inf: $(grep -iwE 'nan|inf' "$R" | head -n 1)"
# the scene, from the tables' headers: derived values and both species
has "$R" "| Γ = Aω²/g (derived) | 1.612 |"
has "$R" "| soft | 50 | 1 | 1 | 3200 | 10 | 0.6731 | 0.03958 |"
has "$R" "| hard | 50 | 1 | 1 | 1200 | 2 | 0.8795 | 0.06418 |"
# the runs: 4 logs, each with its summary line; the steps are the logs' sum
steps=$(awk '/^(dem|probe): [0-9]+ steps/ { s += $2 } END { print s }' "$O"/logs/*.log)
has "$R" "| **total** | 4 | 4 | $steps ("
has "$R" "| probe | 2 | 2 |"
# one table row per cell; the cells left out grouped by flag, the cells of
# the region without a row as not measured
[[ $(grep -c '^| (4,4) |\|^| (8,4) |' "$R") == 2 ]] || fail "$R: expected one row for each of (4,4) and (8,4)"
has "$R" "| \`too_few_forces\` | 2 | (4,4) (8,4) | fewer than 2 forces"
has "$R" "| not measured | 54 | (3,2) (4,2) (5,2) "
has "$R" "0 of the 56 cells of the region are used; 56 are left out"
has "$R" "**Uniformity:** the coefficients of variation cannot be computed (\`too_few_cells\`, 0 cells used)"

# (2) hand-set values: a copy without the snapshot
H=$scratch/hand
mkdir -p "$H"
cp -r "$O/logs" "$O/temps.tsv" "$H/"
# flow: Jy = +0.02 in the region's centre column i = 6, -0.01 in its edge
# columns 3 and 9, 0 elsewhere, every error 0.001; rows 2..9: 8 cells per column
awk -F '\t' -v OFS='\t' '/^#/ { print; next } !n++ { for (k = 1; k <= NF; k++) c[$k] = k; print; next }
    { $c["Jy"] = ($1 == 6) ? 0.02 : (($1 == 3 || $1 == 9) ? -0.01 : 0); $c["Jy_err"] = 0.001; print }' \
    "$O/flow.tsv" > "$H/flow.tsv"
# teff and t0: cell (4,4) finite and ok
awk -F '\t' -v OFS='\t' '!/^#/ && $1 == 4 && $2 == 4 { $0 = "4\t4\t12.3456\t0.678\t0.05\t0.01\t0.8\t2\tok" } 1' \
    "$O/teff.tsv" > "$H/teff.tsv"
# summary: CV(Teff) - CV(T0) = 0.20 +- sqrt(0.05^2 + 0.02^2) = 0.20 +- 0.054, 3.7 sigma
awk -F '\t' -v OFS='\t' '
    !/^#/ && $1 == 4 && $2 == 4 { $0 = "4\t4\t12.3456\t0.678\t0.2\t1.2\t24.84\t1.4\tok\t0.05" }
    /^# summary\./ { split($0, w, " ")
        v["summary.cells_used"] = 3; v["summary.T0_mean"] = 2.4567; v["summary.T0_mean_err"] = 0.1234
        v["summary.Teff_cv"] = 0.30; v["summary.Teff_cv_err"] = 0.05; v["summary.T0_cv"] = 0.10; v["summary.T0_cv_err"] = 0.02
        v["summary.flag"] = "ok"
        if (w[2] in v) $0 = "# " w[2] " " v[w[2]] }
    1' "$O/t0.tsv" > "$H/t0.tsv"
bash "$SRC/pipelines/figures.sh" "$H" 2> /dev/null
for f in $FIGS; do is_png "$H/fig/$f.png"; done
[[ ! -e $H/fig/snapshot.png ]] || fail "figures.sh made a snapshot without snapshot.traj"
rm -r "$H/fig"
bash "$SRC/pipelines/figures.sh" "$H" teff flow 2> /dev/null
for f in teff flow; do is_png "$H/fig/$f.png"; done
[[ $(ls "$H/fig") == $'flow.png\nteff.png' ]] || fail "figures.sh teff flow made: $(ls "$H/fig")"
bash "$SRC/pipelines/figures.sh" "$H" 2> /dev/null
bash "$SRC/pipelines/report.sh" "$H" "$S" > "$H/report.md"
R=$H/report.md
! grep -qF "fig/snapshot.png" "$R" || fail "$R: links a snapshot that does not exist"
# centre: 0.02 +- 0.001 sqrt(8)/8 = 0.00035; edges: -0.01 +- 0.001 sqrt(16)/16 = 0.00025
has "$R" "| centre of the region | 6 | 8 | 0.02000 ± 0.00035 | up |"
has "$R" "| edges of the region | 3 9 | 16 | -0.01000 ± 0.00025 | down |"
has "$R" "Centre minus edges: 0.03000 ± 0.00043 (69.3 σ). **The flow is up in the centre column of the region and down at its edges, as in the paper"
has "$R" "**Mean T0 = 2.46 ± 0.12 m d²/t²** over 3 cells."
has "$R" "CV(Teff) − CV(T0) = 0.200 ± 0.054 (errors combined in quadrature; 3.7 σ). CV(T0) < CV(Teff) beyond the errors"
has "$R" "| (4,4) | 12.35 ± 0.68 | 0.050 ± 0.010 | 0.8 | 2 | \`ok\` | 0.200 ± 0.050 | 24.8 ± 1.4 | \`ok\` |"
has "$R" "1 of the 56 cells of the region are used; 55 are left out"

# (3) refusals, exit 2 with a message naming the file
rm "$H/t0.tsv"
set +e
bash "$SRC/pipelines/report.sh" "$H" "$S" > /dev/null 2> "$scratch/err"; rc=$?
set -e
[[ $rc == 2 ]] || fail "report.sh without t0.tsv: exit $rc, expected 2"
grep -q "^report.sh: error: $H/t0.tsv: missing" "$scratch/err" || fail "report.sh message: $(cat "$scratch/err")"
set +e
bash "$SRC/pipelines/figures.sh" "$H" > /dev/null 2> "$scratch/err"; rc=$?
set -e
[[ $rc == 2 ]] || fail "figures.sh without t0.tsv: exit $rc, expected 2"
grep -q "^figures.sh: error: $H/t0.tsv: missing" "$scratch/err" || fail "figures.sh message: $(cat "$scratch/err")"
bash "$SRC/pipelines/figures.sh" "$H" flow tf 2> "$scratch/err" || fail "figures.sh flow tf without t0.tsv: $(cat "$scratch/err")"
set +e
bash "$SRC/pipelines/figures.sh" "$H" flow t1 > /dev/null 2> "$scratch/err"; rc=$?
set -e
[[ $rc == 2 ]] && grep -q "^figures.sh: error: unknown figure 't1' (expected flow, tf, teff, t0 or snapshot)" "$scratch/err" ||
    fail "figures.sh flow t1: exit $rc, $(cat "$scratch/err")"
set +e
bash "$SRC/pipelines/figures.sh" "$H" snapshot > /dev/null 2> "$scratch/err"; rc=$?
set -e
[[ $rc == 2 ]] && grep -q "^figures.sh: error: $H/snapshot.traj: missing" "$scratch/err" ||
    fail "figures.sh snapshot without snapshot.traj: exit $rc, $(cat "$scratch/err")"
set +e
bash "$SRC/pipelines/figures.sh" > /dev/null 2> "$scratch/err"; rc=$?
set -e
[[ $rc == 2 ]] && grep -q "^figures.sh: error: usage" "$scratch/err" || fail "figures.sh without OUT: exit $rc, $(cat "$scratch/err")"
set +e
bash "$SRC/pipelines/report.sh" "$O" > /dev/null 2> "$scratch/err"; rc=$?
set -e
[[ $rc == 2 ]] && grep -q "^report.sh: error: usage" "$scratch/err" || fail "report.sh with one argument: exit $rc, $(cat "$scratch/err")"
echo "figures_report: ok"
