#!/usr/bin/env bash
# Issue 3, test 4 (einstein's part): hand-written counts (tests/data/einstein-
# flags-*.counts, worked out in einstein-flags.md) give the exact flow and
# temperatures and the flags empty, flow_unresolved, drift_negative,
# drift_unresolved and too_few_blocks, with nan (never inf) where a value
# cannot be computed; mismatched grids and wrong roles are refused with exit 2
# naming the files; --help exits 0, bad options 2.
source "$2/tests/support/cli-test.sh" "$@"
D=$SRC/tests/data
source "$SRC/tests/support/expect.sh"
# get FILE COLUMN CONDITION: the column of the row(s) where the awk CONDITION
# (on named columns c["name"]) holds.
get() {
    awk -F'\t' -v want="$2" '/^#/ {next} !n {for (k = 1; k <= NF; k++) c[$k] = k; n = 1; next}
        '"$3"' {print $c[want]}' "$1"
}
# near A B: |A - B| <= 1e-12 (|B| + 1)
near() { awk -v a="$1" -v b="$2" 'BEGIN {d = a - b; if (d < 0) d = -d; s = b < 0 ? -b : b; exit !(d <= 1e-12 * (s + 1))}'; }
check() {  # check FILE COLUMN CONDITION EXPECTED (a number, or a word compared as text)
    local v
    v=$(get "$1" "$2" "$3")
    [ -n "$v" ] || fail "$1: no row where $3"
    if [[ "$4" =~ ^-?[0-9.]+$ ]]; then near "$v" "$4" || fail "$1 $3: $2 = $v, expected $4"
    else [ "$v" = "$4" ] || fail "$1 $3: $2 = $v, expected $4"; fi
}

"$BIN/einstein" "$D/einstein-flags-base.counts" > "$scratch/base.flow"
head -1 "$scratch/base.flow" | grep -q '^# vibrotemp-flow 1$' || fail "not a flow table"
grep -q "^i	j	occupancy	Jx	Jx_err	Jy	Jy_err	Pxout	Pyout	ex	ey	Pperp	Pperp_err	flag$" "$scratch/base.flow" ||
    fail "flow columns"
grep -q '^# base_file .*einstein-flags-base.counts$' "$scratch/base.flow" || fail "base_file line"
grep -q '^# program einstein ' "$scratch/base.flow" || fail "provenance"
c1='$c["i"] == 1'; c2='$c["i"] == 2'; c3='$c["i"] == 3'
check "$scratch/base.flow" flag "$c1" empty
check "$scratch/base.flow" occupancy "$c1" 0
for col in Jx Jx_err Jy Jy_err Pxout Pyout ex ey Pperp Pperp_err; do check "$scratch/base.flow" $col "$c1" nan; done
check "$scratch/base.flow" flag "$c2" flow_unresolved
check "$scratch/base.flow" Jx "$c2" 0
for col in ex ey Pperp Pperp_err; do check "$scratch/base.flow" $col "$c2" nan; done
check "$scratch/base.flow" flag "$c3" ok
check "$scratch/base.flow" occupancy "$c3" 400
check "$scratch/base.flow" Jx "$c3" 0.2
check "$scratch/base.flow" Jx_err "$c3" 0
check "$scratch/base.flow" Jy "$c3" 0
check "$scratch/base.flow" Pxout "$c3" 0.4
check "$scratch/base.flow" Pyout "$c3" 0.2
check "$scratch/base.flow" ex "$c3" 0
check "$scratch/base.flow" ey "$c3" 1
check "$scratch/base.flow" Pperp "$c3" 0.2

"$BIN/einstein" --base "$D/einstein-flags-base.counts" "$D/einstein-flags-probe-a.counts" \
    "$D/einstein-flags-probe-b.counts" > "$scratch/t.temps"
head -1 "$scratch/t.temps" | grep -q '^# vibrotemp-temps 1$' || fail "not a temps table"
grep -q "^i	j	f_over_mg	f	Jperp	Jperp_err	Pperp	T	T_err	flag$" "$scratch/t.temps" || fail "temps columns"
[ "$(grep -vc '^#' "$scratch/t.temps")" = 5 ] || fail "expected 4 rows: $(cat "$scratch/t.temps")"
[ "$(grep -c '^# force_cell ' "$scratch/t.temps")" = 4 ] || fail "the force_cell lines should be listed"
check "$scratch/t.temps" flag "$c3"' && $c["f_over_mg"] == 0.1' ok
check "$scratch/t.temps" f "$c3"' && $c["f_over_mg"] == 0.1' 1
check "$scratch/t.temps" Jperp "$c3"' && $c["f_over_mg"] == 0.1' 0.1
check "$scratch/t.temps" Pperp "$c3"' && $c["f_over_mg"] == 0.1' 0.2
check "$scratch/t.temps" T "$c3"' && $c["f_over_mg"] == 0.1' 1
check "$scratch/t.temps" T_err "$c3"' && $c["f_over_mg"] == 0.1' 0
check "$scratch/t.temps" flag "$c1" empty
check "$scratch/t.temps" T "$c1" nan
check "$scratch/t.temps" flag "$c3"' && $c["f_over_mg"] == 0.2' drift_negative
check "$scratch/t.temps" Jperp "$c3"' && $c["f_over_mg"] == 0.2' -0.1
check "$scratch/t.temps" T "$c3"' && $c["f_over_mg"] == 0.2' nan
check "$scratch/t.temps" flag "$c2" drift_unresolved
check "$scratch/t.temps" Jperp "$c2" 0.0025
err=$(get "$scratch/t.temps" Jperp_err "$c2")
awk -v e="$err" 'BEGIN {exit !(e > 0.0137684 && e < 0.0137694)}' || fail "Jperp_err of (2,1) is $err, not 0.0137689"
check "$scratch/t.temps" T "$c2" nan
! grep -v '^#' "$scratch/base.flow" "$scratch/t.temps" | grep -qiw inf || fail "inf in a table"

# One block: every error is nan and flagged.
"$BIN/cellify" --blocks 1 "$D/cellify-hand.traj" > "$scratch/one.counts" 2> /dev/null
"$BIN/einstein" "$scratch/one.counts" > "$scratch/one.flow"
[ "$(get "$scratch/one.flow" flag '$c["occupancy"] > 0' | sort -u)" = too_few_blocks ] ||
    fail "one block should give too_few_blocks: $(cat "$scratch/one.flow")"
! grep -v '^#' "$scratch/one.flow" | grep -qiw inf || fail "inf in the one-block flow"

# Grids and roles.
"$BIN/cellify" --blocks 2 --nx 4 "$D/cellify-hand.traj" > "$scratch/nx4.counts" 2> /dev/null
"$BIN/cellify" --blocks 2 "$D/cellify-hand.traj" > "$scratch/nx3.counts" 2> /dev/null
expect 2 "nx3.counts and .*nx4.counts describe different scenes or grids: 'grid'" "$BIN/einstein" "$scratch/nx3.counts" "$scratch/nx4.counts"
expect 2 "nx3.counts and .*probe-a.counts describe different scenes or grids" "$BIN/einstein" --base "$scratch/nx3.counts" "$D/einstein-flags-probe-a.counts"
expect 2 "differ in 'force_cell'" "$BIN/einstein" "$D/einstein-flags-base.counts" "$D/einstein-flags-probe-a.counts"
expect 0 'flow of forced runs' "$BIN/einstein" "$D/einstein-flags-probe-a.counts"
expect 2 'given with --base' "$BIN/einstein" --base "$D/einstein-flags-probe-a.counts" "$D/einstein-flags-probe-b.counts"
expect 2 'no force_cell lines' "$BIN/einstein" --base "$D/einstein-flags-base.counts" "$D/einstein-flags-base.counts"
expect 2 'no probe counts file' "$BIN/einstein" --base "$D/einstein-flags-base.counts"
expect 2 'no counts file given' "$BIN/einstein"
expect 2 'cannot open' "$BIN/einstein" "$scratch/missing.counts"
expect 2 'expected a counts table' "$BIN/einstein" "$scratch/base.flow"
expect 2 'see --help' "$BIN/einstein" --no-such-option "$D/einstein-flags-base.counts"
"$BIN/einstein" --help > "$scratch/help" || fail "einstein --help failed"
grep -q 'Example' "$scratch/help" || fail "--help lacks an example"
echo "einstein flags: ok"
