#!/usr/bin/env bash
# correct: --help, and every refusal exits 2 with a message naming the file.
set -euo pipefail
BIN=$1
D=$2/tests/data
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
TEFF=$D/extrap-golden.teff FLOW=$D/correct-flow.tsv

"$BIN/correct" --help > "$tmp/help"
grep -q 'Usage: correct --flow FLOW.tsv TEFF.tsv' "$tmp/help"
grep -q 'min-denom-sigmas.*3' "$tmp/help"
grep -q 'Example' "$tmp/help"

expect_fail() {
    local pattern=$1
    shift
    local rc=0
    "$BIN/correct" "$@" > "$tmp/out" 2> "$tmp/err" || rc=$?
    if [ "$rc" != 2 ] || ! grep -q -- "$pattern" "$tmp/err"; then
        echo "correct $*: exit $rc, stderr:" >&2
        cat "$tmp/err" >&2
        echo "(expected exit 2 and '$pattern')" >&2
        exit 1
    fi
    grep -q '^correct: error: ' "$tmp/err"
    ! grep -q '^[^#]' "$tmp/out"
}

# Tables of the wrong kind either way round.
expect_fail "correct-flow.tsv:1: expected a teff table ('vibrotemp-teff'), found 'vibrotemp-flow'" --flow "$FLOW" "$FLOW"
expect_fail "extrap-golden.teff:1: expected a flow table" --flow "$TEFF" "$TEFF"
expect_fail "extrap-f0.1.temps:1: expected a teff table" --flow "$FLOW" "$D/extrap-f0.1.temps"
# Missing columns.
sed 's/\tJy_err\t/\tJyerr\t/' "$FLOW" > "$tmp/cols.flow"
expect_fail "cols.flow:13: expected the flow columns" --flow "$tmp/cols.flow" "$TEFF"
sed 's/\tslope_err\t/\t/' "$TEFF" > "$tmp/cols.teff"
expect_fail "cols.teff:.*expected the teff columns" --flow "$FLOW" "$tmp/cols.teff"
# Mismatched grid or scene between the two tables, naming both.
sed 's/^# grid 5 5 1 vessel/# grid 5 6 1 vessel/' "$FLOW" > "$tmp/grid.flow"
expect_fail "$TEFF and $tmp/grid.flow describe different scenes or grids: 'grid'" --flow "$tmp/grid.flow" "$TEFF"
sed 's/^# gravity 98/# gravity 9.8/' "$FLOW" > "$tmp/g.flow"
expect_fail "'gravity' is '98' in $TEFF but '9.8' in $tmp/g.flow" --flow "$tmp/g.flow" "$TEFF"
# A teff cell the flow table does not have.
grep -v -P '^3\t3\t' "$FLOW" > "$tmp/hole.flow"
expect_fail "extrap-golden.teff:21: cell (3,3) is not in the flow table $tmp/hole.flow" --flow "$tmp/hole.flow" "$TEFF"
# Bad flow rows: read by the flow table's one reader.
sed 's/^3\t3\t1000\t/6\t3\t1000\t/' "$FLOW" > "$tmp/outside.flow"
expect_fail "outside.flow:26: column i: expected a cell index in 1..5, found 6" --flow "$tmp/outside.flow" "$TEFF"
{ cat "$FLOW"; grep -P '^3\t3\t' "$FLOW"; } > "$tmp/dup.flow"
expect_fail "dup.flow:39: cell (3,3) given twice in the flow table" --flow "$tmp/dup.flow" "$TEFF"
# Bad rows.
sed 's/^3\t3\t.*$/3\t3\tnan\tnan\tnan\tnan\tnan\t3\tok/' "$TEFF" > "$tmp/nan.teff"
expect_fail "nan.teff:21: Teff is nan but the flag is 'ok'" --flow "$FLOW" "$tmp/nan.teff"
{ cat "$TEFF"; grep -P '^3\t3\t' "$TEFF"; } > "$tmp/dup.teff"
expect_fail "dup.teff:26: cell (3,3) appears twice" --flow "$FLOW" "$tmp/dup.teff"
# Files and options.
expect_fail "flow FLOW.tsv is required" "$TEFF"
expect_fail "no teff table given" --flow "$FLOW"
expect_fail "no-such.teff: cannot open" --flow "$FLOW" "$tmp/no-such.teff"
expect_fail "cannot both be standard input" --flow - - < "$TEFF"
expect_fail "min-denom-sigmas must be" --min-denom-sigmas -1 --flow "$FLOW" "$TEFF"
echo "correct refusals ok"
