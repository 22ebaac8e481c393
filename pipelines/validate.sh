#!/usr/bin/env bash
# The validate campaign: lattice walkers whose temperature is known exactly
# (tests/gen/walkers.cpp: hops along the force follow p exp(+-f l / 2T))
# through the whole analysis chain cellify -> einstein -> extrap, for
# several temperatures, forces and independent replicas. Writes
# OUT/validate.tsv (recovered Teff +- error against the exact T, the pull)
# and OUT/validate.md (the pull distribution and what to conclude).
# Usage: pipelines/validate.sh BIN OUT "TEMPERATURES" "FORCES" REPLICAS FRAMES
set -euo pipefail
bin=$1 out=$2 temps=$3 forces=$4 replicas=$5 frames=$6
mkdir -p "$out/validate"
w=$out/validate
: > "$w/log"
trap 'echo "validate: error: a step failed; its messages:" >&2; cat "$w/log" >&2' ERR
# A 5x4 grid, a drift along y so that e_perp = (-1, 0); forced cells (2,2)
# and (4,3) (3 apart), force along e_perp. gravity = mass = 1: f = f/mg.
grid=(--nx 5 --ny 4 --walkers 200 --frames "$frames" --hop 0.1 --drift-y 0.02 --gravity 1 --mass 1)
printf 'T_exact\treplica\ti\tj\tTeff\tTeff_err\tpull\tflag\n' > "$w/rows.tsv"
for T in $temps; do
    for ((r = 1; r <= replicas; r++)); do
        seed=$((r * 1000 + ${#T} * 7919 + $(printf '%s' "$T" | cksum | cut -d' ' -f1) % 1000))
        "$bin/gen-walkers" "${grid[@]}" --seed "$seed" --temperature "$T" | "$bin/cellify" --blocks 32 > "$w/base.counts" 2>> "$w/log"
        probes=()
        k=0
        for f in $forces; do
            k=$((k + 1))
            "$bin/gen-walkers" "${grid[@]}" --seed $((seed + 100 * k)) --temperature "$T" \
                --force "2 2 -1 0 $f" --force "4 3 -1 0 $f" | "$bin/cellify" --blocks 32 > "$w/probe-$k.counts" 2>> "$w/log"
            probes+=("$w/probe-$k.counts")
        done
        "$bin/einstein" --base "$w/base.counts" "${probes[@]}" 2>> "$w/log" | "$bin/extrap" - 2>> "$w/log" |
            awk -F'\t' -v T="$T" -v r="$r" '!/^#/ && $1 != "i" {
                pull = ($4 > 0) ? ($3 - T) / $4 : "nan"
                printf "%s\t%d\t%s\t%s\t%s\t%s\t%s\t%s\n", T, r, $1, $2, $3, $4, pull, $9 }' >> "$w/rows.tsv"
    done
done
rm -f "$w"/*.counts "$w/log"
mv "$w/rows.tsv" "$out/validate.tsv"

awk -F'\t' 'NR > 1 && $8 == "ok" { n++; s += $7; ss += $7 * $7; a = ($7 < 0 ? -$7 : $7); if (a > 3) out3++
                                    nT[$1]++; sT[$1] += $5; qT[$1] += $5 * $5 }
    NR > 1 && $8 != "ok" { bad++ }
    END {
        mean = s / n; sd = sqrt((ss - n * mean * mean) / (n - 1))
        print "# Validation: walkers of known temperature through cellify, einstein and extrap\n"
        print "Lattice walkers hop between cell centres with exactly known probabilities; in the forced"
        print "cells the hops along the force follow p exp(+-f l / 2T), so the chain must give back T"
        print "(up to the curvature of T(f) = (f l/2)/sinh(f l/2T), below 1 % at these forces)."
        print "Every row of `validate.tsv` is one cell of one replica; pull = (Teff - T) / Teff_err.\n"
        # Plain means: 1/err^2 weights would favour the fits that fluctuated low.
        printf "| T exact | fits | mean Teff | its error (s/sqrt(n)) |\n| --- | --- | --- | --- |\n"
        for (T in nT) { m = sT[T] / nT[T]; v = nT[T] > 1 ? (qT[T] - nT[T] * m * m) / (nT[T] - 1) : 0
                        printf "| %s | %d | %.4g | %.2g |\n", T, nT[T], m, sqrt(v / nT[T]) }
        printf "\nPulls: %d fits, mean %.3f, standard deviation %.3f, %d beyond 3 sigma; %d fits flagged.\n", n, mean, sd, out3, bad
        verdict = (sd > 0.75 && sd < 1.33 && (mean < 0 ? -mean : mean) < 3 / sqrt(n) + 0.1) ? "honest" : "NOT honest"
        printf "\n**Conclusion:** the error bars are %s: the pulls have mean %.2f (expected 0 +- %.2f) and\n", verdict, mean, 1 / sqrt(n)
        printf "standard deviation %.2f (expected 1).\n", sd
    }' "$out/validate.tsv" > "$out/validate.md.tmp"
mv "$out/validate.md.tmp" "$out/validate.md"
cat "$out/validate.md" | tail -4
