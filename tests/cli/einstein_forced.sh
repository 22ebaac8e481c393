#!/usr/bin/env bash
# Issue 3, test 3: walkers whose hops along e_perp in the forced cells follow
# p+- = p exp(+-f ELL / 2T). The baseline drifts along x, so e_perp = (0, 1)
# exactly and P_perp = 2p; each probe run forces two cells along (0, 1) at one
# f_over_mg (f = f_over_mg * mass * gravity). Then J_perp = 2 p ELL
# sinh(f ELL / 2T), and einstein's T = (f/2) P_perp ELL^2 / J_perp must equal
# (f ELL / 2) / sinh(f ELL / 2T) within 3 of its error bars, at every force.
# At the largest force that differs from T itself by many error bars, which
# shows that the test can tell the two apart.
source "$2/tests/support/cli-test.sh" "$@"
T=2.5 G=10 ELL=1
gen=("$BIN/gen-walkers" --nx 5 --ny 4 --ell $ELL --walkers 500 --frames 4000 --hop 0.1 --drift-x 0.04
     --temperature $T --mass 1 --gravity $G)
"${gen[@]}" --seed 1 | "$BIN/cellify" --blocks 32 > "$scratch/base.counts" 2> /dev/null
probes=()
seed=1
for f in 0.1 0.2 0.4 0.5; do
    seed=$((seed + 1))
    "${gen[@]}" --seed $seed --force "2 2 0 1 $f" --force "5 2 0 1 $f" |
        "$BIN/cellify" --blocks 32 > "$scratch/probe-$f.counts" 2> /dev/null
    probes+=("$scratch/probe-$f.counts")
done
"$BIN/einstein" --base "$scratch/base.counts" "${probes[@]}" > "$scratch/t.temps"
[ "$(grep -vc '^#' "$scratch/t.temps")" = 9 ] || fail "expected 8 rows: $(cat "$scratch/t.temps")"
awk -F'\t' -v T=$T -v ell=$ELL -v g=$G '
    /^#/ {next}
    !n {for (k = 1; k <= NF; k++) c[$k] = k; n = 1; next}
    {
        f = $c["f"]; x = f * ell / (2 * T)
        want = (f * ell / 2) / ((exp(x) - exp(-x)) / 2)
        z = ($c["T"] - want) / $c["T_err"]
        printf "cell (%d,%d) f/mg %s: T = %.4f +- %.4f, expected %.4f (z = %.2f)\n",
               $c["i"], $c["j"], $c["f_over_mg"], $c["T"], $c["T_err"], want, z
        if ($c["flag"] != "ok" || $c["f"] != $c["f_over_mg"] * g) {print "  bad flag or f"; bad = 1}
        if (z > 3 || z < -3) {print "  more than 3 sigma off"; bad = 1}
        if ($c["f_over_mg"] == 0.5 && (($c["T"] - T) / $c["T_err"]) > -3) {print "  cannot tell T(f) from T"; bad = 1}
    }
    END {exit bad}' "$scratch/t.temps" > "$scratch/report" || fail "$(cat "$scratch/report")"
cat "$scratch/report"
echo "einstein forced: ok"
