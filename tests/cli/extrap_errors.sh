#!/usr/bin/env bash
# extrap: --help, and every refusal exits 2 with a message naming the file.
source "$2/tests/support/cli-test.sh" "$@"
D=$SRC/tests/data
source "$SRC/tests/support/expect.sh"
T1=$D/extrap-f0.1.temps T2=$D/extrap-f0.2.temps

"$BIN/extrap" --help > "$scratch/help"
grep -q 'Usage: extrap' "$scratch/help"
grep -q 'max-rel-error.*0.5' "$scratch/help"
grep -q 'Example' "$scratch/help"

# Another kind of table given as temps.
refused extrap "correct-flow.tsv:1: expected a temps table" "$T1" "$D/correct-flow.tsv"
# A missing column.
sed 's/\tT_err\t/\tTerr\t/' "$T2" > "$scratch/cols.temps"
refused extrap "cols.temps:13: expected the temps columns" "$T1" "$scratch/cols.temps"
# Another grid, another scene; the seed may differ (it does between these files).
sed 's/^# grid 5 5 1 vessel/# grid 6 5 1 vessel/' "$T2" > "$scratch/grid.temps"
refused extrap "extrap-f0.1.temps and $scratch/grid.temps describe different scenes or grids: 'grid'" "$T1" "$scratch/grid.temps"
sed 's/^# scene.cells.nx 5/# scene.cells.nx 6/' "$T2" > "$scratch/scene.temps"
refused extrap "'scene.cells.nx' is '5' in $T1 but '6' in $scratch/scene.temps" "$T1" "$scratch/scene.temps"
# Bad rows.
sed 's/^4\t3\t0.2\t19.6\t/4\t0\t0.2\t19.6\t/' "$T2" > "$scratch/cell.temps"
refused extrap "cell.temps:18: column j: expected a cell index" "$scratch/cell.temps"
sed 's/^4\t3\t0.2\t19.6\t/4\t6\t0.2\t19.6\t/' "$T2" > "$scratch/outside.temps"
refused extrap "outside.temps:18: column j: expected a cell index in 1..5, found 6" "$scratch/outside.temps"
grep -v '^# grid ' "$T2" > "$scratch/nogrid.temps"
refused extrap "nogrid.temps: header has no 'grid' line" "$T1" "$scratch/nogrid.temps"
sed 's/\tok$/\tok ok/' "$T2" > "$scratch/flag.temps"
refused extrap "flag.temps:14: column flag: expected a flag word, found 'ok ok'" "$scratch/flag.temps"
sed 's/^4\t3\t0.2\t19.6\t/4\t3\t0.2\tabc\t/' "$T2" > "$scratch/num.temps"
refused extrap "num.temps:18: column f: expected a number, found 'abc'" "$scratch/num.temps"
printf '# vibrotemp-temps 1\ni\tj\n' > "$scratch/short.temps"
refused extrap "short.temps:2: expected the temps columns" "$scratch/short.temps"
# Files, options.
refused extrap "no-such.temps: cannot open" "$scratch/no-such.temps"
refused extrap "no temps table given" 
refused extrap "'-' (standard input) given more than once" - - < "$T1"
refused extrap "max-rel-error must be" --max-rel-error 0 "$T1"
refused extrap "min-p-value must be" --min-p-value 1 "$T1"
refused extrap "unrecognised option\|unrecognized option" --no-such-option "$T1"
echo "extrap refusals ok"
