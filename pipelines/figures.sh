#!/usr/bin/env bash
# The figures of one campaign: every script of pipelines/plots/ on the tables
# of OUT, into OUT/fig/NAME.png (the snapshot only when OUT/snapshot.traj
# exists). Each PNG is written to a temporary name and renamed when complete.
# Usage: pipelines/figures.sh OUT        (GNUPLOT=... to choose the gnuplot)
set -euo pipefail
# numbers with a decimal point whatever the user's locale
unset LC_ALL
export LC_NUMERIC=C

die() { echo "figures.sh: error: $*" >&2; exit 2; }
[[ $# -eq 1 ]] || die "usage: figures.sh OUT (found $# arguments)"
out=${1%/}
plots=$(cd "$(dirname "${BASH_SOURCE[0]}")/plots" && pwd)
gnuplot=${GNUPLOT:-gnuplot}
# the paths go into gnuplot strings between single quotes
[[ $out != *"'"* && $plots != *"'"* ]] || die "$out: a path with a single quote cannot be passed to gnuplot"
for t in flow temps teff t0; do
    [[ -r $out/$t.tsv ]] || die "$out/$t.tsv: missing, expected the campaign's $t table"
done
mkdir -p "$out/fig"

# plot NAME 'gnuplot assignments of the inputs'
# The scripts pick a cell's rows by plotting NaN for every other row, and
# cells or rows without a finite value are normal in a campaign: gnuplot's
# warnings about plots without valid points say nothing and are dropped.
plot() {
    local png=$out/fig/$1.png
    "$gnuplot" -e "$2; out='$png.tmp'" "$plots/$1.gp" \
        2> >(grep -v -e 'warning: No valid data points found' -e 'warning: All points out of range' -e '^$' >&2) ||
        { rm -f "$png.tmp"; die "$plots/$1.gp failed for $out"; }
    mv "$png.tmp" "$png"
}

plot flow "in='$out/flow.tsv'"
plot tf "in='$out/temps.tsv'; teff='$out/teff.tsv'"
plot teff "in='$out/teff.tsv'"
plot t0 "in='$out/t0.tsv'"
if [[ -e $out/snapshot.traj ]]; then
    plot snapshot "in='$out/snapshot.traj'"
fi
