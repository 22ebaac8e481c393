#!/usr/bin/env bash
# The figures of one campaign: the scripts of pipelines/plots/ on the tables
# of OUT, into OUT/fig/NAME.png: those named, or all of them (the snapshot
# only when OUT/snapshot.traj exists). Makefile.pipeline makes each figure
# by its own rule, so that make -j draws them side by side, the flow
# field's as soon as its table is there. Each PNG is written to a temporary
# name and renamed when complete.
# Usage: pipelines/figures.sh OUT [FIGURE...]   FIGURE: flow tf teff t0 snapshot
#        (GNUPLOT=... to choose the gnuplot)
set -euo pipefail
# numbers with a decimal point whatever the user's locale
unset LC_ALL
export LC_NUMERIC=C

die() { echo "figures.sh: error: $*" >&2; exit 2; }
[[ $# -ge 1 ]] || die "usage: figures.sh OUT [FIGURE...] (found no arguments)"
out=${1%/}
shift
plots=$(cd "$(dirname "${BASH_SOURCE[0]}")/plots" && pwd)
gnuplot=${GNUPLOT:-gnuplot}
# the paths go into gnuplot strings between single quotes
[[ $out != *"'"* && $plots != *"'"* ]] || die "$out: a path with a single quote cannot be passed to gnuplot"

# Each figure's inputs as gnuplot assignments, and the files they name.
declare -A assign=([flow]="in='$out/flow.tsv'" [tf]="in='$out/temps.tsv'; teff='$out/teff.tsv'"
                   [teff]="in='$out/teff.tsv'" [t0]="in='$out/t0.tsv'" [snapshot]="in='$out/snapshot.traj'")
declare -A needs=([flow]=flow.tsv [tf]="temps.tsv teff.tsv" [teff]=teff.tsv [t0]=t0.tsv [snapshot]=snapshot.traj)
figures=("$@")
if [[ ${#figures[@]} -eq 0 ]]; then
    figures=(flow tf teff t0)
    [[ ! -e $out/snapshot.traj ]] || figures+=(snapshot)
fi
for f in "${figures[@]}"; do
    [[ -n ${needs[$f]:-} ]] || die "unknown figure '$f' (expected flow, tf, teff, t0 or snapshot)"
    for file in ${needs[$f]}; do
        [[ -r $out/$file ]] || die "$out/$file: missing, expected the campaign's ${file%.*} (figure $f)"
    done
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

for f in "${figures[@]}"; do plot "$f" "${assign[$f]}"; done
