# The last frame of a TEXT trajectory: every disk drawn as a circle of its
# radius, coloured by species, with the vessel's side walls and bottom, the
# cell grid (vessel frame) and the region (paper fig. 7a).
# Usage: gnuplot -e "in='OUT/snapshot.traj'; out='OUT/fig/snapshot.png'" snapshot.gp
# Positions are lab-frame x, y; the bottom of that frame is at y_b. Particles
# are ordered by species, in the order of the header's species lines.

# 'KEY value...' lines of the trajectory header: word n of KEY's first line ("" if absent)
header_word(f, k, n) = system(sprintf("awk -v k='%s' -v n=%d '$1 == k { print $(1 + n); exit } /^end_header$/ { exit }' '%s'", k, n, f))
if (header_word(in, 'format', 1) ne 'text') {
    print sprintf("snapshot.gp: %s: expected a text trajectory (dem --format text), found format '%s'", in, header_word(in, 'format', 1))
    exit status 2
}

# the disks of the last frame: x y radius species-number, and the frame's t y_b
disks = sprintf("< awk '\
    /^end_header$/ { body = 1; next } \
    !body && $1 == \"species\" { ns++; count[ns] = $3; radius[ns] = $4 } \
    !body && $1 == \"frame_fields\" { nff = NF - 1 } \
    !body && $1 == \"particle_fields\" { npf = NF - 1 } \
    body && NF > 0 { last = $0 } \
    END { n = split(last, v, \" \"); p = nff; \
          for (s = 1; s <= ns; s++) for (c = 0; c < count[s]; c++) { \
              print v[p + 1], v[p + 2], radius[s], s; p += npf } }' '%s'", in)
last_frame = system(sprintf("awk '/^end_header$/ { body = 1; next } body && NF > 0 { last = $0 } END { print last }' '%s'", in))
t = word(last_frame, 1) + 0
yb = word(last_frame, 2) + 0

width = header_word(in, 'width', 1) + 0
ell = header_word(in, 'scene.cells.ell', 1) + 0
nx = header_word(in, 'scene.cells.nx', 1) + 0
ny = header_word(in, 'scene.cells.ny', 1) + 0
frame = header_word(in, 'scene.cells.frame', 1)
region = header_word(in, 'scene.cells.region', 1).' '.header_word(in, 'scene.cells.region', 2).' '. \
         header_word(in, 'scene.cells.region', 3).' '.header_word(in, 'scene.cells.region', 4)
names = system(sprintf("awk '$1 == \"species\" { printf \"%%s \", $2 } /^end_header$/ { exit }' '%s'", in))
counts = system(sprintf("awk '$1 == \"species\" { printf \"%%s \", $3 } /^end_header$/ { exit }' '%s'", in))
nspecies = words(names)
# e of a species section, or of [contact] for the one species of [particles]
restitution(s) = (e_ = header_word(in, sprintf('scene.species.%s.e', word(names, s)), 1), \
    e_ ne '' ? e_ : header_word(in, 'scene.contact.e', 1))
species_title(s) = sprintf("%s: %s disks%s", word(names, s), word(counts, s), \
    (restitution(s) eq '' ? '' : sprintf(", e = %.2f", restitution(s) + 0)))
colour(s) = word("#f28e2b #4e79a7 #59a14f #e15759 #b07aa1", (s - 1) % 5 + 1)

# the grid is counted from the bottom in the vessel frame, from y = 0 in the lab frame
y0 = (frame eq 'lab') ? 0 : yb
top = y0 + ny * ell
set terminal pngcairo size 700, 900 font 'Sans,12'
set output out
set size ratio -1
set xrange [-0.8 : width + 0.8]
set yrange [(yb < y0 ? yb : y0) - 0.8 : top + 0.5]
set xtics 1 out nomirror
set ytics 2 out nomirror
set xlabel 'x  (particle diameters d)'
set ylabel 'height y, lab frame  (d)'
set title sprintf("Bed at t = %.2f (last frame), bottom at y_b = %.2f", t, yb)
set for [k=0:nx] arrow from k*ell, y0 to k*ell, top nohead back lc rgb '#e4e4e4'
set for [k=0:ny] arrow from 0, y0 + k*ell to nx*ell, y0 + k*ell nohead back lc rgb '#e4e4e4'
if (words(region) == 4) {
    set object 1 rectangle from (word(region, 1) - 1)*ell, y0 + (word(region, 3) - 1)*ell \
        to word(region, 2)*ell, y0 + word(region, 4)*ell front fillstyle empty border lc rgb '#c00000' lw 2 dt 2
}
set arrow from 0, yb to 0, top nohead front lw 3 lc rgb '#333333'
set arrow from width, yb to width, top nohead front lw 3 lc rgb '#333333'
set arrow from 0, yb to width, yb nohead front lw 3 lc rgb '#333333'
set key outside bottom center horizontal font 'Sans,11'
set style fill solid 0.9 border lc rgb '#222222'

plot for [s=1:nspecies] disks using ($4 == s ? $1 : NaN):2:3 \
        with circles lc rgb colour(s) title species_title(s) noenhanced, \
     NaN with lines lw 2 dt 2 lc rgb '#c00000' title (words(region) == 4 ? 'region' : '')
