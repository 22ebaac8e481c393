# The corrected temperature T0 against Teff, with both errors, and the mean T0
# over the cells used with its standard error as a band (paper fig. 6 / 10).
# Usage: gnuplot -e "in='OUT/t0.tsv'; out='OUT/fig/t0.png'" t0.gp
# Cells flagged ok (those of the summary) are filled; flagged cells with a
# finite T0 are open grey symbols. The axes span the ok cells (all cells with
# a finite T0 if none is ok) with their error bars, each bar counted up to the
# size of its value, and the mean band: a flagged cell or a bar of more than
# 100 % may reach beyond the frame. The dotted line T0 = (1 + sqrt 2) Teff is
# the correction of a parallel flow field (S = 0): the distance from it is the
# neighbours' effect.

# '# KEY value...' header lines of a table (also the summary lines after the
# rows): word n of KEY's first line ("" if absent)
header_word(f, k, n) = system(sprintf("awk -v k='%s' -v n=%d '$1 == \"#\" && $2 == k { print $(2 + n); exit }' '%s'", k, n, f))
header_num(f, k) = (s_ = header_word(f, k, 1), (s_ eq '' || s_ eq 'nan') ? NaN : s_ + 0)
set datafile commentschars '#'
set datafile columnheaders

finite(x) = x == x
mean = header_num(in, 'summary.T0_mean')
mean_err = header_num(in, 'summary.T0_mean_err')
used = header_num(in, 'summary.cells_used')
sflag = header_word(in, 'summary.flag', 1)
usable(x, e) = finite(x) && finite(e)
# value and error to the error's second significant digit, without exponents
decimals(e) = (finite(e) && e > 0) ? (d_ = 1 - floor(log10(e)), d_ < 0 ? 0 : d_) : -1
fixed(x, d) = (d < 0) ? sprintf("%.3g", x) : sprintf(sprintf("%%.%df", d), x)

# the ranges (a bar of more than 100 % says little and would squash the
# rest); stats leaves its variables undefined when no point is valid
undefine STATS_*
stats in using (strcol("flag") eq 'ok' && usable(column("T0"), column("T0_err")) ? column("Teff") : NaN) nooutput
n_ok = exists("STATS_records") ? STATS_records : 0
sel(x) = (n_ok > 0) ? (strcol("flag") eq 'ok' ? x : NaN) : x
bar(x, e) = (e < abs(x)) ? e : abs(x)
undefine STATS_*
stats in using (finite(column("T0")) ? sel(column("Teff") - bar(column("Teff"), column("Teff_err"))) : NaN) nooutput
xlo = exists("STATS_min") ? STATS_min : 0
undefine STATS_*
stats in using (finite(column("T0")) ? sel(column("Teff") + bar(column("Teff"), column("Teff_err"))) : NaN) nooutput
xhi = exists("STATS_max") ? STATS_max : 1
undefine STATS_*
stats in using (sel(column("T0") - bar(column("T0"), column("T0_err")))) nooutput
ylo = exists("STATS_min") ? STATS_min : 0
undefine STATS_*
stats in using (sel(column("T0") + bar(column("T0"), column("T0_err")))) nooutput
yhi = exists("STATS_max") ? STATS_max : 1
if (finite(mean)) { ylo = (mean - mean_err < ylo) ? mean - mean_err : ylo; yhi = (mean + mean_err > yhi) ? mean + mean_err : yhi }
pad(lo, hi) = (hi > lo) ? 0.08 * (hi - lo) : (lo != 0 ? 0.5 * abs(lo) : 1)
set xrange [xlo - pad(xlo, xhi) : xhi + pad(xlo, xhi)]
set yrange [ylo - pad(ylo, yhi) : yhi + pad(ylo, yhi)]

set terminal pngcairo size 900, 760 font 'Sans,12'
set output out
set xlabel 'Teff  (m d^2 / t^2)'
set ylabel 'T0 = Teff (1 + {/Symbol \326}2) / (1 + S)  (m d^2 / t^2)'
if (finite(mean)) {
    set title sprintf("Corrected T0 against Teff: mean T0 = %s ± %s over %d cells", \
        fixed(mean, decimals(mean_err)), fixed(mean_err, decimals(mean_err)), used)
    set object 1 rectangle from graph 0, first mean - mean_err to graph 1, first mean + mean_err \
        behind fillcolor rgb '#c6dbef' fillstyle solid 0.6 noborder
    set arrow 1 from graph 0, first mean to graph 1, first mean nohead lc rgb '#08519c' lw 2
} else {
    set title sprintf("Corrected T0 against Teff: no mean (%d cells used, %s)", used, sflag) noenhanced
}
if (!exists("STATS_records")) {
    set label 2 'no cell has a finite T0' at graph 0.5, graph 0.5 center font 'Sans,16' tc rgb '#aa0000'
}
set grid lc rgb '#e5e5e5'
set key outside below center Left reverse maxrows 2 width 2 font 'Sans,11'
set style line 1 lc rgb '#08519c' pt 7 ps 1.2 lw 1.2
set style line 2 lc rgb '#999999' pt 6 ps 1.2 lw 1

plot in using (strcol("flag") eq 'ok' ? column("Teff") : NaN):"T0":"Teff_err":"T0_err" \
        with xyerrorbars ls 1 title 'cells used (flag ok)', \
     in using (strcol("flag") eq 'ok' ? NaN : column("Teff")):"T0":"Teff_err":"T0_err" \
        with xyerrorbars ls 2 title 'flagged cells (not in the mean)', \
     in using "Teff":(strcol("flag") eq 'ok' ? column("T0") : NaN):(sprintf("(%d,%d)", column("i"), column("j"))) \
        with labels offset 0.4, 0.6 left font 'Sans,8' tc rgb '#555555' notitle, \
     (1 + sqrt(2)) * x with lines dt 3 lc rgb '#444444' title 'T0 = (1 + {/Symbol \326}2) Teff (parallel flow, S = 0)', \
     NaN with lines lw 2 lc rgb '#08519c' title (finite(mean) ? 'mean T0 ± its error' : '')
