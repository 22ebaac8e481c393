#!/usr/bin/env bash
# The reduced convergence campaign (pipelines/convergence.sh reduced) and its
# tables:
# - the statistical error falls as 1/sqrt(t): the exponent of T and of Teff,
#   measured (one slope of ln error against ln run length over the cells,
#   from disjoint stretches of fixed-seed frictionless runs), is within 0.15
#   of -1/2, from at least 3 cells with at least 3 run lengths each;
# - the planner's run times are finite and grow as the target error falls;
# - the phase-mean error of e and of t_c falls at every step of
#   steps_per_contact (10 ... 400), and the energy error of the elastic gas
#   at 400 is far below that at 10 (the expected ratio is 1600);
# - the sampling table has every interval and cell, finite costs;
# - every table and the report exist, the report has its three sections
#   and holds no inf or nan; every figure is a PNG;
# - refusals: a wrong mode or number of arguments (exit 2, with the message).
# In the sanitizer build (VT_SANITIZE) the campaign is the smoke mode instead:
# the same stages, options and tables at a seventh of the steps (and a fifth
# of the analysis runs), which sanitizes the same code; its runs are too short
# for the statistics, so the three statistical checks (the exponents, the
# error falling with run length, the planner growing) and the report's
# freedom from nan are left to the Release build, and the rest is checked
# as above. The reduced campaign costs 3 minutes of core time under
# AddressSanitizer, the smoke one 40 s.
source "$2/tests/support/cli-test.sh" "$@"
cd "$SRC"
# rows of a table without its '#' lines and column line
rows() { awk -F'\t' '!/^#/ && ++n > 1' "$1"; }
mode=reduced
! sanitized || mode=smoke
statistics() { [[ $mode == reduced ]]; }

rc=0
pipelines/convergence.sh "$BIN" "$scratch" "$mode" 2> "$scratch/err" || rc=$?
[[ $rc -eq 0 ]] || { cat "$scratch/err" >&2; fail "convergence.sh $mode exited $rc"; }
grep -qx "# mode $mode" "$scratch/convergence-time.tsv" || fail "convergence-time.tsv: not of mode $mode"

for t in time exponents planner sampling dt; do
    f=$scratch/convergence-$t.tsv
    [[ -s $f ]] || fail "$f missing"
    head -n 1 "$f" | grep -Eq '^# vibrotemp-(convergence-'"$t"'|discretisation) 1$' || fail "$f: no magic line"
    [[ $(rows "$f" | wc -l) -ge 3 ]] || fail "$f: too few rows"
    ! grep -qiw inf "$f" || fail "$f holds inf"
done

# the exponents: measured from at least 3 cells of at least 3 run lengths
rows "$scratch/convergence-exponents.tsv" | awk -F'\t' -v statistics="$(statistics && echo 1)" '
    $2 == "all" { all[$1] = $3; pts[$1] = $5 }
    $2 != "all" && $5 >= 3 { cells[$1]++ }
    END {
        for (q in all) printf "convergence: %s exponent %s from %d points of %d cells\n", q, all[q], pts[q], cells[q]
        if (!("T" in all) || !("Teff" in all)) { print "FAIL: no fitted exponent of T or Teff"; exit 1 }
        if (!statistics) exit 0
        for (q in all) {
            if (all[q] == "nan" || all[q] + 0.5 > 0.15 || all[q] + 0.5 < -0.15) { print "FAIL: " q " exponent " all[q] " is not within 0.15 of -0.5"; exit 1 }
            if (cells[q] < 3) { print "FAIL: " q " fitted from fewer than 3 cells"; exit 1 }
        }
    }' || fail "exponents"
# every fitted error is finite and positive, and each cell's error falls from its shortest fitted run to the whole run
rows "$scratch/convergence-time.tsv" | awk -F'\t' -v statistics="$(statistics && echo 1)" '
    $12 == 1 { if ($10 == "nan" || $10 <= 0) { print "FAIL: fitted row with error " $10; exit 1 }
               c = $1 " " $2 "," $3; if (!(c in first)) first[c] = $10; last[c] = $10 }
    END { if (statistics) for (c in first) if (!(last[c] < first[c])) { print "FAIL: " c ": the error does not fall with run length"; exit 1 } }' ||
    fail "time table"
! statistics || rows "$scratch/convergence-planner.tsv" | awk -F'\t' '
    { if ($2 == "nan" || $2 <= prev) { print "FAIL: planner run time " $2 " for " $1 " (previous " prev ")"; exit 1 } prev = $2 }' ||
    fail "planner"

# discretisation: e and t_c fall at every step; the energy error falls overall
rows "$scratch/convergence-dt.tsv" | awk -F'\t' '
    function abs(x) { return x < 0 ? -x : x }
    { n++; spc[n] = $1; e[n] = abs($3); tc[n] = abs($5); en[n] = $8 }
    END {
        if (n != 7 || spc[1] != 10 || spc[n] != 400) { print "FAIL: expected steps_per_contact 10 ... 400"; exit 1 }
        for (k = 2; k <= n; k++)
            if (!(e[k] < e[k - 1]) || !(tc[k] < tc[k - 1])) { print "FAIL: the error of e or t_c does not fall from " spc[k - 1] " to " spc[k]; exit 1 }
        if (!(en[n] < en[1] / 100)) { print "FAIL: energy error " en[n] " at 400 not far below " en[1] " at 10"; exit 1 }
        printf "convergence: e error %.3g at 10, %.3g at 50, %.3g at 400 steps per contact\n", e[1], e[4], e[n]
    }' || fail "discretisation"

# sampling: 5 intervals x 6 cells x 2 quantities, finite positive costs
rows "$scratch/convergence-sampling.tsv" | awk -F'\t' '
    { n++; se[$1] = 1; if (!($13 > 0) || !($14 > 0)) { print "FAIL: cost " $13 " " $14 " at sample_every " $1; exit 1 } }
    END { if (n != 60 || length(se) != 5) { print "FAIL: " n " sampling rows, expected 60"; exit 1 } }' || fail "sampling"

md=$scratch/convergence.md
[[ -s $md ]] || fail "no report"
for h in '## 1. Statistical error against run time' '## 2. Sampling interval' '## 3. Discretisation error against cost' \
         '**Planner**' '**What to conclude:**'; do
    grep -qF -- "$h" "$md" || fail "report: no '$h'"
done
! grep -qiw inf "$md" || fail "report holds inf: $(grep -iw inf "$md" | head -2)"
! statistics || ! grep -qiw nan "$md" || fail "report holds nan: $(grep -iw nan "$md" | head -2)"
for p in time sampling dt; do
    png=$scratch/fig/convergence-$p.png
    [[ $(head -c 8 "$png" | od -An -tx1 | tr -d ' \n') == 89504e470d0a1a0a ]] || fail "$png: not a PNG"
done

# refusals
rc=0
pipelines/convergence.sh "$BIN" "$scratch/x" fast 2> "$scratch/err" || rc=$?
[[ $rc -eq 2 ]] && grep -q "MODE must be full, reduced or smoke, found 'fast'" "$scratch/err" || fail "a wrong mode: exit $rc, $(cat "$scratch/err")"
rc=0
pipelines/convergence.sh "$BIN" "$scratch/x" 2> "$scratch/err" || rc=$?
[[ $rc -eq 2 ]] && grep -q "usage: convergence.sh BIN OUT MODE" "$scratch/err" || fail "two arguments: exit $rc"
echo "convergence: $mode campaign as expected"
