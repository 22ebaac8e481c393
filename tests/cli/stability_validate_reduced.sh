#!/usr/bin/env bash
# Reduced versions of the stability and validate campaigns:
# - every stiff or extreme case ends as the stability table says it should
#   (ran / refused / aborted), with no inf anywhere;
# - walkers of known T through cellify, einstein and extrap give pulls
#   (Teff - T)/error whose mean is 0 within 3 standard errors and none beyond 4.
source "$2/tests/support/cli-test.sh" "$@"
cd "$SRC"

pipelines/stability.sh "$BIN" "$scratch" 2 2> "$scratch/stability.err" ||
    { echo "FAIL: stability:"; cat "$scratch/stability.err"; exit 1; }
[[ $(awk -F'\t' 'NR > 1' "$scratch/stability.tsv" | wc -l) -ge 12 ]] || { echo "FAIL: stability cases missing"; exit 1; }
awk -F'\t' 'NR > 1 && $2 != $3 { print "FAIL: " $1 ": expected " $2 ", got " $3; bad = 1 } END { exit bad }' "$scratch/stability.tsv"
grep -q 'refused below 10' "$scratch/stability.tsv" || { echo "FAIL: the too-large dt message"; exit 1; }
echo "stability: every case as expected"

pipelines/validate.sh "$BIN" "$scratch" "0.5 1" "0.2 0.5" 3 8000 > /dev/null
awk -F'\t' 'NR > 1 && $8 == "ok" { n++; s += $7; a = $7 < 0 ? -$7 : $7; if (a > max) max = a }
    END { mean = s / n
          printf "validate: %d fits, mean pull %.3f, largest |pull| %.2f\n", n, mean, max
          if (n < 8) { print "FAIL: too few fits"; exit 1 }
          if ((mean < 0 ? -mean : mean) > 3 / sqrt(n)) { print "FAIL: the mean pull is not 0 within 3 standard errors"; exit 1 }
          if (max > 4) { print "FAIL: a pull beyond 4 sigma"; exit 1 } }' "$scratch/validate.tsv"
