#!/usr/bin/env bash
# extrap: --help, and every refusal exits 2 with a message naming the file.
set -euo pipefail
BIN=$1
D=$2/tests/data
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
T1=$D/extrap-f0.1.temps T2=$D/extrap-f0.2.temps

"$BIN/extrap" --help > "$tmp/help"
grep -q 'Usage: extrap' "$tmp/help"
grep -q 'max-rel-error.*0.5' "$tmp/help"
grep -q 'Example' "$tmp/help"

# expect_fail PATTERN ARGS...: exit status 2, the pattern on stderr, nothing on stdout.
expect_fail() {
    local pattern=$1
    shift
    local rc=0
    "$BIN/extrap" "$@" > "$tmp/out" 2> "$tmp/err" || rc=$?
    if [ "$rc" != 2 ] || ! grep -q -- "$pattern" "$tmp/err"; then
        echo "extrap $*: exit $rc, stderr:" >&2
        cat "$tmp/err" >&2
        echo "(expected exit 2 and '$pattern')" >&2
        exit 1
    fi
    grep -q '^extrap: error: ' "$tmp/err"
    ! grep -q '^[^#]' "$tmp/out"
}

# Another kind of table given as temps.
expect_fail "correct-flow.tsv:1: expected a temps table" "$T1" "$D/correct-flow.tsv"
# A missing column.
sed 's/\tT_err\t/\tTerr\t/' "$T2" > "$tmp/cols.temps"
expect_fail "cols.temps:13: expected the temps columns" "$T1" "$tmp/cols.temps"
# Another grid, another scene; the seed may differ (it does between these files).
sed 's/^# grid 5 5 1 vessel/# grid 6 5 1 vessel/' "$T2" > "$tmp/grid.temps"
expect_fail "extrap-f0.1.temps and $tmp/grid.temps describe different scenes or grids: 'grid'" "$T1" "$tmp/grid.temps"
sed 's/^# scene.cells.nx 5/# scene.cells.nx 6/' "$T2" > "$tmp/scene.temps"
expect_fail "'scene.cells.nx' is '5' in $T1 but '6' in $tmp/scene.temps" "$T1" "$tmp/scene.temps"
# Bad rows.
sed 's/^4\t3\t0.2\t19.6\t/4\t0\t0.2\t19.6\t/' "$T2" > "$tmp/cell.temps"
expect_fail "cell.temps:18: column j: expected a cell index" "$tmp/cell.temps"
sed 's/^4\t3\t0.2\t19.6\t/4\t6\t0.2\t19.6\t/' "$T2" > "$tmp/outside.temps"
expect_fail "outside.temps:18: column j: expected a cell index in 1..5, found 6" "$tmp/outside.temps"
grep -v '^# grid ' "$T2" > "$tmp/nogrid.temps"
expect_fail "nogrid.temps: header has no 'grid' line" "$T1" "$tmp/nogrid.temps"
sed 's/\tok$/\tok ok/' "$T2" > "$tmp/flag.temps"
expect_fail "flag.temps:14: column flag: expected a flag word, found 'ok ok'" "$tmp/flag.temps"
sed 's/^4\t3\t0.2\t19.6\t/4\t3\t0.2\tabc\t/' "$T2" > "$tmp/num.temps"
expect_fail "num.temps:18: column f: expected a number, found 'abc'" "$tmp/num.temps"
printf '# vibrotemp-temps 1\ni\tj\n' > "$tmp/short.temps"
expect_fail "short.temps:2: expected the temps columns" "$tmp/short.temps"
# Files, options.
expect_fail "no-such.temps: cannot open" "$tmp/no-such.temps"
expect_fail "no temps table given" 
expect_fail "'-' (standard input) given more than once" - - < "$T1"
expect_fail "max-rel-error must be" --max-rel-error 0 "$T1"
expect_fail "min-p-value must be" --min-p-value 1 "$T1"
expect_fail "unrecognised option\|unrecognized option" --no-such-option "$T1"
echo "extrap refusals ok"
