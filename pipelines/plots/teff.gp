# The map of Teff over the region (paper fig. 4 / 9): one box per cell coloured
# by Teff, its value and error printed; a flagged cell is hatched with its flag
# printed, a cell without a Teff (nan, or no row) is grey.
# Usage: gnuplot -e "in='OUT/teff.tsv'; out='OUT/fig/teff.png'" teff.gp
# The colour scale spans the cells flagged ok (all finite cells if none is).

# '# KEY value...' header lines of a table: word n of KEY's first line ("" if absent)
header_word(f, k, n) = system(sprintf("awk -v k='%s' -v n=%d '$1 == \"#\" && $2 == k { print $(2 + n); exit }' '%s'", k, n, f))
set datafile commentschars '#'
set datafile columnheaders

ell = header_word(in, 'scene.cells.ell', 1) + 0
frame = header_word(in, 'scene.cells.frame', 1)
i_min = header_word(in, 'scene.cells.region', 1) + 0
i_max = header_word(in, 'scene.cells.region', 2) + 0
j_min = header_word(in, 'scene.cells.region', 3) + 0
j_max = header_word(in, 'scene.cells.region', 4) + 0
cx(i) = (i - 0.5) * ell
cy(j) = (j - 0.5) * ell
finite(x) = x == x

# the colour range (stats leaves its variables undefined when no point is valid)
undefine STATS_*
stats in using (strcol("flag") eq 'ok' && finite(column("Teff")) ? column("Teff") : NaN) nooutput
if (!exists("STATS_records")) {
    stats in using (finite(column("Teff")) ? column("Teff") : NaN) nooutput
}
if (!exists("STATS_records")) {
    set cbrange [0 : 1]
} else {
    if (STATS_max > STATS_min) { set cbrange [STATS_min : STATS_max] } else { set cbrange [STATS_min - 1 : STATS_max + 1] }
}

ni = i_max - i_min + 1
nj = j_max - j_min + 1
set terminal pngcairo size 170 + 120 * ni, 170 + 95 * nj font 'Sans,11'
set output out
set title sprintf("Teff over the region %d<=i<=%d, %d<=j<=%d\nhatched: flagged (flag printed); grey: no value", i_min, i_max, j_min, j_max) noenhanced offset 0, 1
set xrange [(i_min - 1) * ell : i_max * ell]
set yrange [(j_min - 1) * ell : j_max * ell]
set size ratio -1
set xtics ell out nomirror
set ytics ell out nomirror
set x2range [i_min - 0.5 : i_max + 0.5]
set y2range [j_min - 0.5 : j_max + 0.5]
set x2tics 1 out
set y2tics 1 out
set xlabel 'x  (particle diameters d)'
set ylabel (frame eq 'lab' ? 'height y  (d)' : 'height above the bottom, y - y_b  (d)')
set x2label 'cell i'
set y2label 'cell j'
set cblabel 'Teff  (m d^2 / t^2)'
set palette defined (0 '#6baed6', 0.5 '#ffffcc', 1 '#fb6a4a')
set colorbox user origin screen 0.87, graph 0 size character 1.5, graph 1
set rmargin at screen 0.78
set lmargin 10
unset key
# cells without a value show the background
set object 1 rectangle from graph 0, 0 to graph 1, 1 behind fillcolor rgb '#cccccc' fillstyle solid 1.0 noborder
set style fill solid 1.0 border lc rgb '#555555'
# the printed values on a pale box, readable over the hatching
set style textbox opaque fillcolor rgb '#60ffffff' noborder margins 1, 1

# value and error to the error's second significant digit, without exponents
decimals(e) = (finite(e) && e > 0) ? (d_ = 1 - floor(log10(e)), d_ < 0 ? 0 : d_) : -1
fixed(x, d) = (d < 0) ? sprintf("%.3g", x) : sprintf(sprintf("%%.%df", d), x)
value_label(t, e) = fixed(t, decimals(e))."\n±".fixed(e, decimals(e))
# An expression that reads a nan column is undefined as a whole (also a
# string one), so the texts test the strings first. The flag of a flagged
# cell goes in a smaller font under its value.
value_text(teff) = (teff eq 'nan') ? '' : value_label(column("Teff"), column("Teff_err"))
flag_y(teff, flag, j) = (flag eq 'ok') ? NaN : cy(j) - ((teff eq 'nan') ? 0 : 0.32 * ell)

plot in using (cx(column("i"))):(strcol("Teff") eq 'nan' ? NaN : cy(column("j"))):(0.5*ell):(0.5*ell):"Teff" \
        with boxxyerror fc palette, \
     in using (cx(column("i"))):(strcol("flag") eq 'ok' ? NaN : cy(column("j"))):(0.5*ell):(0.5*ell) \
        with boxxyerror fs transparent pattern 4 border lc rgb '#555555' lc rgb '#909090', \
     in using (cx(column("i"))):(strcol("Teff") eq 'nan' ? NaN : cy(column("j")) + (strcol("flag") eq 'ok' ? 0 : 0.1 * ell)):\
        (value_text(strcol("Teff"))) with labels boxed font 'Sans,10' noenhanced, \
     in using (cx(column("i"))):(flag_y(strcol("Teff"), strcol("flag"), column("j"))):(strcol("flag")) \
        with labels boxed font 'Sans,8' noenhanced
