#!/usr/bin/env bash
# correct: --help, and every refusal exits 2 with a message naming the file.
source "$2/tests/support/cli-test.sh" "$@"
D=$SRC/tests/data
source "$SRC/tests/support/expect.sh"
TEFF=$D/extrap-golden.teff FLOW=$D/correct-flow.tsv

"$BIN/correct" --help > "$scratch/help"
grep -q 'Usage: correct --flow FLOW.tsv TEFF.tsv' "$scratch/help"
grep -q 'min-denom-sigmas.*3' "$scratch/help"
grep -q 'Example' "$scratch/help"

# Tables of the wrong kind either way round.
refused correct "correct-flow.tsv:1: expected a teff table ('vibrotemp-teff'), found 'vibrotemp-flow'" --flow "$FLOW" "$FLOW"
refused correct "extrap-golden.teff:1: expected a flow table" --flow "$TEFF" "$TEFF"
refused correct "extrap-f0.1.temps:1: expected a teff table" --flow "$FLOW" "$D/extrap-f0.1.temps"
# Missing columns.
sed 's/\tJy_err\t/\tJyerr\t/' "$FLOW" > "$scratch/cols.flow"
refused correct "cols.flow:13: expected the flow columns" --flow "$scratch/cols.flow" "$TEFF"
sed 's/\tslope_err\t/\t/' "$TEFF" > "$scratch/cols.teff"
refused correct "cols.teff:.*expected the teff columns" --flow "$FLOW" "$scratch/cols.teff"
# Mismatched grid or scene between the two tables, naming both.
sed 's/^# grid 5 5 1 vessel/# grid 5 6 1 vessel/' "$FLOW" > "$scratch/grid.flow"
refused correct "$TEFF and $scratch/grid.flow describe different scenes or grids: 'grid'" --flow "$scratch/grid.flow" "$TEFF"
sed 's/^# gravity 98/# gravity 9.8/' "$FLOW" > "$scratch/g.flow"
refused correct "'gravity' is '98' in $TEFF but '9.8' in $scratch/g.flow" --flow "$scratch/g.flow" "$TEFF"
# A teff cell the flow table does not have.
grep -v -P '^3\t3\t' "$FLOW" > "$scratch/hole.flow"
refused correct "extrap-golden.teff:21: cell (3,3) is not in the flow table $scratch/hole.flow" --flow "$scratch/hole.flow" "$TEFF"
# Bad flow rows: read by the flow table's one reader.
sed 's/^3\t3\t1000\t/6\t3\t1000\t/' "$FLOW" > "$scratch/outside.flow"
refused correct "outside.flow:26: column i: expected a cell index in 1..5, found 6" --flow "$scratch/outside.flow" "$TEFF"
{ cat "$FLOW"; grep -P '^3\t3\t' "$FLOW"; } > "$scratch/dup.flow"
refused correct "dup.flow:39: cell (3,3) given twice in the flow table" --flow "$scratch/dup.flow" "$TEFF"
# Bad rows.
sed 's/^3\t3\t.*$/3\t3\tnan\tnan\tnan\tnan\tnan\t3\tok/' "$TEFF" > "$scratch/nan.teff"
refused correct "nan.teff:21: Teff is nan but the flag is 'ok'" --flow "$FLOW" "$scratch/nan.teff"
{ cat "$TEFF"; grep -P '^3\t3\t' "$TEFF"; } > "$scratch/dup.teff"
refused correct "dup.teff:26: cell (3,3) appears twice" --flow "$FLOW" "$scratch/dup.teff"
# Files and options.
refused correct "flow FLOW.tsv is required" "$TEFF"
refused correct "no teff table given" --flow "$FLOW"
refused correct "no-such.teff: cannot open" --flow "$FLOW" "$scratch/no-such.teff"
refused correct "cannot both be standard input" --flow - - < "$TEFF"
refused correct "min-denom-sigmas must be" --min-denom-sigmas -1 --flow "$FLOW" "$TEFF"
echo "correct refusals ok"
