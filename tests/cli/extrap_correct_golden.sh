#!/usr/bin/env bash
# Golden outputs of extrap and correct on a hand-made 5x5 case: three temps
# tables (f/mg = 0.1, 0.2, 0.4) and a flow table in tests/data; the expected
# tables were computed independently (closed-form fit, finite-difference error
# propagation) by tests/data/correct-golden.py. Compared line by line, all but
# the provenance lines, numbers to 1e-8 relative.
source "$2/tests/support/cli-test.sh" "$@"
D=$2/tests/data
T1=$D/extrap-f0.1.temps T2=$D/extrap-f0.2.temps T4=$D/extrap-f0.4.temps FLOW=$D/correct-flow.tsv

same_table() {  # same_table GOT EXPECTED
    awk -v got="$1" -v want="$2" '
        function load(file, arr,   n, line) {
            n = 0
            while ((getline line < file) > 0)
                if (line !~ /^# (program|command) /) arr[++n] = line
            close(file)
            return n
        }
        function num(s) { return s ~ /^[-+]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?$/ }
        function abs(x) { return x < 0 ? -x : x }
        BEGIN {
            n = load(got, g); m = load(want, w)
            if (n != m) { printf "%s: %d lines, expected %d\n", got, n, m; exit 1 }
            for (k = 1; k <= n; k++) {
                sep = g[k] ~ /^#/ ? " " : "\t"
                a = split(g[k], x, sep); b = split(w[k], y, sep)
                bad = a != b
                for (f = 1; f <= a && !bad; f++)
                    if (num(x[f]) && num(y[f])) {
                        scale = abs(x[f]) > abs(y[f]) ? abs(x[f]) : abs(y[f])
                        bad = abs(x[f] - y[f]) > 1e-8 * scale + 1e-12
                    } else bad = x[f] != y[f]
                if (bad) { printf "%s line %d:\n  got      %s\n  expected %s\n", got, k, g[k], w[k]; exit 1 }
            }
        }'
}
rows() { grep -v '^#' "$@"; }

# extrap on the three files.
"$BIN/extrap" "$T1" "$T2" "$T4" > "$scratch/out.teff" 2> "$scratch/err"
same_table "$scratch/out.teff" "$D/extrap-golden.teff"
grep -q '^extrap: 8 cells: 6 ok, 1 too_few_forces, 1 large_error$' "$scratch/err"
grep -q "^# command .*extrap" "$scratch/out.teff"
[ "$(grep -c '^# program einstein' "$scratch/out.teff")" = 1 ]  # the input header once

# The same from standard input, and in another order (same rows).
"$BIN/extrap" - "$T2" "$T4" < "$T1" > "$scratch/stdin.teff" 2> /dev/null
same_table "$scratch/stdin.teff" "$D/extrap-golden.teff"
"$BIN/extrap" "$T4" "$T1" "$T2" 2> /dev/null | rows > "$scratch/order.rows"
rows "$D/extrap-golden.teff" > "$scratch/golden.rows"
same_table "$scratch/order.rows" "$scratch/golden.rows"

# --drop-flagged: exactly the golden rows whose flag is ok.
"$BIN/extrap" --drop-flagged "$T1" "$T2" "$T4" > "$scratch/drop.teff" 2> /dev/null
grep -q '^# extrap.drop_flagged 1$' "$scratch/drop.teff"
rows "$scratch/drop.teff" > "$scratch/drop.rows"
awk -F'\t' 'NR == 1 || $9 == "ok"' "$scratch/golden.rows" > "$scratch/golden-ok.rows"
same_table "$scratch/drop.rows" "$scratch/golden-ok.rows"
[ "$(wc -l < "$scratch/drop.rows")" = 7 ]

# correct on the golden teff table, and on extrap's output through a pipe.
"$BIN/correct" --flow "$FLOW" "$D/extrap-golden.teff" > "$scratch/out.t0" 2> "$scratch/err"
same_table "$scratch/out.t0" "$D/correct-golden.t0"
grep -q '^correct: 8 cells: .*3 cells used; T0 = ' "$scratch/err"
"$BIN/extrap" "$T1" "$T2" "$T4" 2> /dev/null | "$BIN/correct" --flow "$FLOW" - > "$scratch/pipe.t0" 2> /dev/null
same_table "$scratch/pipe.t0" "$D/correct-golden.t0"
# Never inf.
! grep -qi 'inf' <(rows "$scratch/out.t0")
echo "extrap/correct golden outputs match"
