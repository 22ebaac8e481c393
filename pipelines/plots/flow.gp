# The baseline flow field J(i,j) over the whole grid as arrows, the region of
# the temperature measurement as a rectangle (paper fig. 2 / 7b).
# Usage: gnuplot -e "in='OUT/flow.tsv'; out='OUT/fig/flow.png'" flow.gp
# J = ell (P(+) - P(-)) is a displacement per snapshot, in particle diameters d.
# Arrows are black where |J| exceeds twice its standard error, light where the
# direction is not resolved; cells whose flag is not ok get a grey dot.

# '# KEY value...' header lines of the table: word n of KEY's first line ("" if absent)
header_word(f, k, n) = system(sprintf("awk -v k='%s' -v n=%d '$1 == \"#\" && $2 == k { print $(2 + n); exit }' '%s'", k, n, f))
header_num(f, k) = (s_ = header_word(f, k, 1), (s_ eq '' || s_ eq 'nan') ? NaN : s_ + 0)
set datafile commentschars '#'
set datafile columnheaders

ell = header_num(in, 'scene.cells.ell')
nx = header_num(in, 'scene.cells.nx')
ny = header_num(in, 'scene.cells.ny')
width = header_num(in, 'scene.vessel.width')
dts = header_num(in, 'sample_dt')
frame = header_word(in, 'scene.cells.frame', 1)
i_min = header_word(in, 'scene.cells.region', 1) + 0
i_max = header_word(in, 'scene.cells.region', 2) + 0
j_min = header_word(in, 'scene.cells.region', 3) + 0
j_max = header_word(in, 'scene.cells.region', 4) + 0

mag(x, y) = sqrt(x**2 + y**2)
# the error of |J| from the errors of its components
magerr(x, xe, y, ye) = mag(x, y) > 0 ? sqrt((x*xe)**2 + (y*ye)**2) / mag(x, y) : NaN
# (stats leaves its variables undefined when no J is finite)
undefine STATS_*
stats in using (mag(column("Jx"), column("Jy"))) nooutput
jmax = (exists("STATS_max") && STATS_max > 0) ? STATS_max : 1
# the longest arrow spans 0.9 cell; round the reference arrow to 1, 2 or 5 x 10^n
scale = 0.9 * ell / jmax
ref = 10**floor(log10(jmax))
ref = (jmax >= 5*ref) ? 5*ref : ((jmax >= 2*ref) ? 2*ref : ref)

resolved(x, xe, y, ye) = mag(x, y) > 2 * magerr(x, xe, y, ye)
cx(i) = (i - 0.5) * ell
cy(j) = (j - 0.5) * ell

set terminal pngcairo size 800, 950 font 'Sans,12'
set output out
set size ratio -1
set xrange [-0.5 : nx*ell + 0.5]
set yrange [-0.5 : ny*ell + 1.6]
set xtics 1 out nomirror
set ytics 1 out nomirror
set xlabel 'x  (particle diameters d)'
set ylabel (frame eq 'lab' ? 'height y  (d)' : 'height above the bottom, y - y_b  (d)')
set title sprintf("Flow J(i,j) of the baseline (f = 0), cells of %g d", ell)
# the grid of cells
set for [k=0:nx] arrow from k*ell, 0 to k*ell, ny*ell nohead back lc rgb '#e8e8e8'
set for [k=0:ny] arrow from 0, k*ell to nx*ell, k*ell nohead back lc rgb '#e8e8e8'
# the vessel: side walls and bottom
set arrow from 0, 0 to 0, ny*ell nohead front lw 3 lc rgb '#444444'
set arrow from width, 0 to width, ny*ell nohead front lw 3 lc rgb '#444444'
set arrow from 0, 0 to width, 0 nohead front lw 3 lc rgb '#444444'
# the region
set object 1 rectangle from (i_min-1)*ell, (j_min-1)*ell to i_max*ell, j_max*ell \
    front fillstyle empty border lc rgb '#c00000' lw 2.5
# the reference arrow, above the grid
set arrow from 0.3*ell, ny*ell + 0.9 to 0.3*ell + ref*scale, ny*ell + 0.9 head filled size 0.25,25 lw 2 lc rgb 'black' front
set label sprintf("= %g d per snapshot (%.3g d/t; snapshot %.3g t)", ref, ref/dts, dts) \
    at 0.45*ell + ref*scale, ny*ell + 0.9 left front font 'Sans,11'
set key outside bottom center horizontal samplen 2 font 'Sans,11'
set bmargin 5.5

plot in using (cx(column("i")) - 0.5*scale*column("Jx")):(cy(column("j")) - 0.5*scale*column("Jy")):\
        (scale*column("Jx")):(scale*column("Jy")):\
        (resolved(column("Jx"), column("Jx_err"), column("Jy"), column("Jy_err")) ? 0x000000 : 0xaaaaaa) \
        with vectors head filled size 0.12,25 lw 1.8 lc rgb variable \
        title 'J (grey: |J| < 2σ)', \
     in using (cx(column("i"))):(strcol("flag") eq 'ok' ? NaN : cy(column("j"))) \
        with points pt 7 ps 1.2 lc rgb '#888888' title 'flag not ok', \
     NaN with lines lw 2.5 lc rgb '#c00000' \
        title sprintf('region %d<=i<=%d, %d<=j<=%d', i_min, i_max, j_min, j_max)
