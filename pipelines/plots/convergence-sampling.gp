# The sampling interval (report 2 of pipelines/convergence.sh): the shift of
# T and of Teff from their values at sample_every = 1, per cell, with the
# paired jackknife error (log x, linear y: shifts have either sign), and the
# cost of each interval per simulated time unit (log-log). The dashed line
# marks the scenes' default interval, 10 steps.
# Usage: gnuplot -e "in='OUT/convergence-sampling.tsv'; out='OUT/fig/convergence-sampling.png'" convergence-sampling.gp

header_rest(f, k) = system(sprintf("awk -v k='%s' '$1 == \"#\" && $2 == k { $1 = $2 = \"\"; sub(/^ +/, \"\"); print; exit }' '%s'", k, f))
set datafile commentschars '#'
set datafile columnheaders
set datafile separator tab

cells = header_rest(in, 'cells')
ncells = words(cells)
ci(n) = int(substr(word(cells, n), 1, strstrt(word(cells, n), ",") - 1))
cj(n) = int(substr(word(cells, n), strstrt(word(cells, n), ",") + 1, 99))
at(q, n) = strcol("quantity") eq q && column("i") == ci(n) && column("j") == cj(n)
# cells side by side around each interval, so that the error bars do not overlap
nudge(n) = 1.06 ** (n - (ncells + 1) / 2.0)

set terminal pngcairo size 1100, 1150 font 'Sans,11'
set output out
set multiplot layout 3, 1 title sprintf("Sampling interval: the same trajectories sampled every 1 ... 20 steps (%s time units per run)\nshift from sample every = 1 with its paired jackknife error; dashed: the default, 10", header_rest(in, 'duration')) font 'Sans,13'
set logscale x
set xrange [0.8 : 25]
set xtics (1, 2, 5, 10, 20)
set grid xtics ytics lc rgb '#dddddd'
set key outside right top font 'Sans,10' samplen 1.5
set arrow 1 from 10, graph 0 to 10, graph 1 nohead dt 2 lw 2 lc rgb '#808080'
set lmargin 12
set rmargin 16
do for [q in "T Teff"] {
    set xlabel 'sample every  (steps of dt)'
    set ylabel sprintf("%s(interval) / %s(1) - 1  (%%)", q, q)
    set title sprintf("%s%s", q, q eq "T" ? sprintf(" at f/mg = %s", header_rest(in, 't_force')) : sprintf(" from f/mg = %s", header_rest(in, 'forces'))) noenhanced
    plot 0 with lines lc rgb '#404040' notitle, \
         for [n = 1 : ncells] in using (at(q, n) ? column("sample_every") * nudge(n) : NaN):(100 * column("shift")):(100 * column("shift_err")) \
             with yerrorlines pt 7 ps 1 lc n title sprintf("cell %s", word(cells, n))
}
set logscale xy
set ylabel 'core-seconds per simulated time unit'
set format y '%g'
set title 'cost of an interval: cellify on the stream, and dem writing it'
unset grid
set grid xtics ytics mytics lc rgb '#dddddd'
plot in using (strcol("quantity") eq "T" && column("i") == ci(1) && column("j") == cj(1) ? column("sample_every") : NaN):"cellify_s_per_time" \
         with linespoints pt 5 lw 2 lc rgb '#1f77b4' title 'cellify', \
     in using (strcol("quantity") eq "T" && column("i") == ci(1) && column("j") == cj(1) ? column("sample_every") : NaN):"dem_s_per_time" \
         with linespoints pt 7 lw 2 lc rgb '#d62728' title 'dem'
unset multiplot
