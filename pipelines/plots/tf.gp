# T(f) of every cell of the region against f/mg with its error bars, and the
# weighted straight line T = Teff + slope f of extrap down to f = 0, one panel
# per row j of the region (paper fig. 3 / 8).
# Usage: gnuplot -e "in='OUT/temps.tsv'; teff='OUT/teff.tsv'; out='OUT/fig/tf.png'" tf.gp
# Points einstein flagged (T = nan) are absent; the open symbol at f = 0 is
# Teff with its error; a cell whose Teff is flagged has its flag in the key and
# a dashed line.

# '# KEY value...' header lines of a table: word n of KEY's first line ("" if absent)
header_word(f, k, n) = system(sprintf("awk -v k='%s' -v n=%d '$1 == \"#\" && $2 == k { print $(2 + n); exit }' '%s'", k, n, f))
set datafile commentschars '#'
set datafile columnheaders

i_min = header_word(in, 'scene.cells.region', 1) + 0
i_max = header_word(in, 'scene.cells.region', 2) + 0
j_min = header_word(in, 'scene.cells.region', 3) + 0
j_max = header_word(in, 'scene.cells.region', 4) + 0
# the flag of cell (i,j) in the teff table ("" when the cell has no row)
teff_flag(i, j) = system(sprintf("awk -F '\t' '/^#/ { next } !c++ { for (k = 1; k <= NF; k++) col[$k] = k; next } $col[\"i\"] == %d && $col[\"j\"] == %d { print $col[\"flag\"]; exit }' '%s'", i, j, teff))

stats in using (column("f") / column("f_over_mg")) nooutput
mg = STATS_mean
stats in using "f_over_mg" nooutput
fmax = STATS_max * 1.08

# is the current row of the table cell (i,j)?
at(i, j) = column("i") == i && column("j") == j

nrow = j_max - j_min + 1
ncol = (nrow > 1) ? 2 : 1
nlay = (nrow + ncol - 1) / ncol

set terminal pngcairo size 1300, 90 + 330 * nlay font 'Sans,11'
set output out
set multiplot layout nlay, ncol title sprintf("T(f) of the cells of rows %d..%d and the weighted straight line T = Teff + slope f\nopen symbol: Teff at f = 0; dashed line: Teff flagged (flag in the key)", j_min, j_max) font 'Sans,13'
set xrange [-0.02 : fmax]
set offsets 0, 0, graph 0.05, graph 0.05
set xlabel 'f / mg'
set ylabel 'T  (m d^2 / t^2)'
set key outside right top vertical Left reverse samplen 1.5 spacing 1.1 font 'Sans,10'
set grid lc rgb '#e0e0e0'
set xtics 0.1
set style line 100 lc rgb '#888888' dt 3
do for [j=j_min:j_max] {
    set title sprintf("row j = %d", j)
    # a row without any finite T gets a fixed range (autoscaling nothing is an error)
    undefine STATS_*
    stats in using (column("j") == j ? column("T") : NaN) nooutput
    if (exists("STATS_records")) {
        set yrange [*:*]
        unset label 2
    } else {
        set yrange [0 : 1]
        set label 2 'no finite T in this row' at graph 0.5, graph 0.5 center tc rgb '#aa0000'
    }
    set arrow 1 from 0, graph 0 to 0, graph 1 nohead ls 100
    plot for [i=i_min:i_max] in \
            using (at(i, j) ? column("f_over_mg") : NaN):(at(i, j) ? column("T") : NaN):"T_err" \
            with yerrorbars lt (i - i_min + 1) pt 7 ps 0.9 \
            title sprintf("(%d,%d) %s", i, j, (fl = teff_flag(i, j), fl eq 'ok' ? '' : (fl eq '' ? 'not measured' : fl))) noenhanced, \
         for [i=i_min:i_max] teff \
            using (at(i, j) && strcol("flag") eq 'ok' ? 0 : NaN):(at(i, j) ? column("Teff") : NaN):(fmax):(column("slope") * mg * fmax) \
            with vectors nohead lt (i - i_min + 1) lw 1.5 notitle, \
         for [i=i_min:i_max] teff \
            using (at(i, j) && strcol("flag") ne 'ok' ? 0 : NaN):(at(i, j) ? column("Teff") : NaN):(fmax):(column("slope") * mg * fmax) \
            with vectors nohead lt (i - i_min + 1) lw 1.5 dt 2 notitle, \
         for [i=i_min:i_max] teff \
            using (at(i, j) ? 0 : NaN):(at(i, j) ? column("Teff") : NaN):"Teff_err" \
            with yerrorbars lt (i - i_min + 1) pt 6 ps 1.2 notitle
}
unset multiplot
