#!/usr/bin/env bash
# The chain gen-walkers -> cellify -> einstein -> extrap (-> correct) on
# lattice walkers with exactly known temperature: in a forced cell the hops
# along the force are p exp(+-f ell/2T), so einstein's T(f) = (f/2)/sinh(f/2T)
# tends to T = 1 as f -> 0. Forces f/mg = 0.1 0.2 0.4 0.5 (gravity 1, so f =
# f/mg); the curvature of T(f) biases the straight-line intercept by +0.3% of
# T, far below the statistical error (~3%). Checks, for each of two forced
# cells: Teff within 3 sigma of T, and, the flow being parallel (a uniform
# drift along x), S within 4 sigma of 0 and T0 within 4 sigma of (1+sqrt2) T
# (4, not 3: these extra checks should not fail by chance, p ~ 1e-4, if the
# generator's random stream changes).
# The force is applied along the exact perpendicular (0, 1) of the drift, so
# no leak of the drift into J_perp (an error of e_perp) enters the test.
source "$2/tests/support/cli-test.sh" "$@"
walkers() { "$BIN/gen-walkers" --nx 6 --ny 3 --walkers 900 --frames 20000 --drift-x 0.04 --gravity 1 \
    --temperature 1 "$@"; }

walkers --seed 11 | "$BIN/cellify" > "$scratch/base.counts" 2> /dev/null
"$BIN/einstein" "$scratch/base.counts" > "$scratch/base.flow"
seed=20
for f in 0.1 0.2 0.4 0.5; do
    seed=$((seed + 1))
    walkers --seed $seed --force "2 2 0 1 $f" --force "5 2 0 1 $f" | "$BIN/cellify" > "$scratch/p$f.counts" 2> /dev/null
    "$BIN/einstein" --base "$scratch/base.counts" "$scratch/p$f.counts" > "$scratch/p$f.temps"
done
"$BIN/extrap" "$scratch"/p0.1.temps "$scratch"/p0.2.temps "$scratch"/p0.4.temps "$scratch"/p0.5.temps > "$scratch/w.teff"
"$BIN/correct" --flow "$scratch/base.flow" "$scratch/w.teff" > "$scratch/w.t0"

awk -F'\t' '
    /^#/ { next }
    $1 == "i" { next }
    { n++; printf "cell (%s,%s): Teff = %s +- %s (n %s, chi2/dof %s, %s)\n", $1, $2, $3, $4, $8, $7, $9
      if ($9 != "ok" || $8 != 4) { print "  expected flag ok and n 4"; bad = 1 }
      d = $3 - 1; if (d < 0) d = -d
      if (!(d < 3 * $4)) { print "  Teff is not within 3 sigma of T = 1"; bad = 1 } }
    END { if (n != 2) { print "expected 2 cells, found " n; bad = 1 }; exit bad }' "$scratch/w.teff"
awk -F'\t' -v t0=$(awk 'BEGIN { printf "%.17g", 1 + sqrt(2) }') '
    /^#/ { next }
    $1 == "i" { next }
    { n++; printf "cell (%s,%s): S = %s +- %s, T0 = %s +- %s (%s)\n", $1, $2, $5, $10, $7, $8, $9
      if ($9 != "ok") { print "  expected flag ok"; bad = 1 }
      s = $5 < 0 ? -$5 : $5
      if (!(s < 4 * $10)) { print "  S is not within 4 sigma of 0"; bad = 1 }
      d = $7 - t0; if (d < 0) d = -d
      if (!(d < 4 * $8)) { print "  T0 is not within 4 sigma of (1+sqrt2) T"; bad = 1 } }
    END { if (n != 2) { print "expected 2 cells, found " n; bad = 1 }; exit bad }' "$scratch/w.t0"
