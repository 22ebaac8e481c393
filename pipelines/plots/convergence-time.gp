# The statistical error of T and of Teff against run length (report 1 of
# pipelines/convergence.sh), log-log, 2 x 2 panels: rows T and Teff, columns
# against the simulated time per run and against the core-seconds the
# estimate's runs cost. One colour per cell; filled points are fitted, open
# ones are not (fewer blocks than fit_min_blocks, or a stretch without a
# usable estimate); the solid line is the fitted law of each cell (the common
# slope through its points), the dashed grey line t^(-1/2) through the median
# error of the whole runs.
# Usage: gnuplot -e "in='OUT/convergence-time.tsv'; exps='OUT/convergence-exponents.tsv'; out='OUT/fig/convergence-time.png'" convergence-time.gp

# the rest of the first '# KEY ...' header line, and the fitted common exponent of a quantity
header_rest(f, k) = system(sprintf("awk -v k='%s' '$1 == \"#\" && $2 == k { $1 = $2 = \"\"; sub(/^ +/, \"\"); print; exit }' '%s'", k, f))
exponent(q) = system(sprintf("awk -F '\t' '$1 == \"%s\" && $2 == \"all\" { print $3, $4 }' '%s'", q, exps))
set datafile commentschars '#'
set datafile columnheaders
set datafile separator tab

cells = header_rest(in, 'cells')
ncells = words(cells)
ci(n) = int(substr(word(cells, n), 1, strstrt(word(cells, n), ",") - 1))
cj(n) = int(substr(word(cells, n), strstrt(word(cells, n), ",") + 1, 99))
mode = header_rest(in, 'mode')
tforce = header_rest(in, 'forces')
at(q, n) = strcol("quantity") eq q && column("i") == ci(n) && column("j") == cj(n)
finite(x) = x == x

set terminal pngcairo size 1400, 1000 font 'Sans,11'
set output out
set multiplot layout 2, 2 title sprintf("Statistical error against run length (%s mode; forces f/mg = %s; T at f/mg = %s)\nfilled: fitted; open: not fitted (too few blocks or an unusable stretch); line: fitted law; dashed: t^{-1/2}", \
    mode, tforce, header_rest(in, 't_force')) font 'Sans,13'
set logscale xy
set grid xtics ytics mxtics mytics lc rgb '#dddddd'
set key top right font 'Sans,10' samplen 1.5

do for [q in "T Teff"] {
    do for [xc in "t_run core_s"] {
        # the t^(-1/2) guide through the median full-run error of the cells
        stats in using (strcol("quantity") eq q && column("stretches") == 1 && finite(column("err")) ? column(xc) : NaN) nooutput
        xfull = STATS_max
        stats in using (strcol("quantity") eq q && column("stretches") == 1 && finite(column("err")) ? column("err") : NaN) nooutput
        yfull = STATS_median
        guide(x) = yfull * (x / xfull) ** -0.5
        set xlabel (xc eq "t_run" ? "simulated time per run  (time units of the paper)" : \
                    sprintf("core-seconds of the runs (baseline + %s)", q eq "T" ? "its probe run" : "every probe run"))
        set ylabel sprintf("standard error of %s  (m d^2 / t^2)", q)
        ex = exponent(q)
        set title sprintf("%s: fitted exponent %.3f ± %.3f (expected -0.5)", q, real(word(ex, 1)), real(word(ex, 2))) noenhanced
        plot for [n = 1 : ncells] in using (at(q, n) && column("fitted") == 1 ? column(xc) : NaN):"err" \
                 with points pt 7 ps 1.2 lc n title sprintf("cell %s", word(cells, n)), \
             for [n = 1 : ncells] in using (at(q, n) && column("fitted") == 0 ? column(xc) : NaN):"err" \
                 with points pt 6 ps 1.2 lc n notitle, \
             for [n = 1 : ncells] in using (at(q, n) ? column(xc) : NaN):"fit_err" with lines lw 1.5 lc n notitle, \
             guide(x) with lines dt 2 lw 2 lc rgb '#808080' title 't^{-1/2}'
    }
}
unset multiplot
