# Discretisation error against cost (report 3 of pipelines/convergence.sh,
# the table of bench-discretisation), log-log: the phase-mean relative errors
# of e and t_c (and the worst single phase of e) and the energy error of an
# elastic gas against the
# core-seconds per simulated time unit of the scene, each point labelled
# with its steps per contact; the dashed line marks the default, 50.
# Usage: gnuplot -e "in='OUT/convergence-dt.tsv'; out='OUT/fig/convergence-dt.png'" convergence-dt.gp

set datafile commentschars '#'
set datafile columnheaders
set datafile separator tab
abs_(x) = x < 0 ? -x : x
positive(x) = (x == x && x != 0) ? abs_(x) : NaN

stats in using (column("steps_per_contact") == 50 ? column("core_s_per_time") : NaN) nooutput
default_cost = exists("STATS_records") && STATS_records > 0 ? STATS_max : NaN

set terminal pngcairo size 1000, 720 font 'Sans,11'
set output out
set logscale xy
set format y '10^{%T}'
set grid xtics ytics mxtics mytics lc rgb '#dddddd'
set xlabel 'cost: core-seconds per simulated time unit of the scene'
set ylabel 'relative error'
set title "Discretisation error against cost (labels: steps per contact; dashed: the default 50)\ne, t_c: mean over impact phases; energy: elastic gas over a fixed simulated time"
set key top right font 'Sans,10'
set offsets graph 0.05, graph 0.08, graph 0.1, graph 0.1
if (default_cost == default_cost) {
    set arrow 1 from default_cost, graph 0 to default_cost, graph 1 nohead dt 2 lw 2 lc rgb '#808080'
    set label 1 'default: 50' at default_cost, graph 0.04 offset 0.5, 0 font 'Sans,10' tc rgb '#606060'
}
plot in using "core_s_per_time":(positive(column("e_rel_err"))) with linespoints pt 7 lw 2 lc rgb '#1f77b4' title '|e error|', \
     in using "core_s_per_time":(positive(column("tc_rel_err"))) with linespoints pt 5 lw 2 lc rgb '#2ca02c' title '|t_c error|', \
     in using "core_s_per_time":(positive(column("e_worst_phase_rel"))) with linespoints pt 6 lw 1 dt 2 lc rgb '#1f77b4' title '|e error|, worst single phase', \
     in using "core_s_per_time":(positive(column("energy_rms"))) with linespoints pt 9 lw 2 lc rgb '#d62728' title 'energy error (rms over gases)', \
     in using "core_s_per_time":(positive(column("e_rel_err"))):(sprintf("%d", column("steps_per_contact"))) with labels offset 0, 1 font 'Sans,9' notitle
