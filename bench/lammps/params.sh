#!/usr/bin/env bash
# The parameters of the LAMMPS peer (bench/lammps/uniform.in), derived from a
# scene as dem resolves it (dem --describe), so that a change of the scene
# or a --set carries over. Writes
#   DIR/params.lmp  LAMMPS `variable` lines, included by uniform.in
#   DIR/init.data   dem's state after run.equilibrate (below), as a LAMMPS data file
# Usage: bench/lammps/params.sh DEM SCENE.ini DIR [--set SECTION.KEY=VALUE ...]
#
# Unit conversion (docs/performance.md). Our normal force is k delta - eta v_n,
# eta a force coefficient (SPEC section 3); LAMMPS's gran/hooke is
# Kn delta - m_eff gamma_n v_n, m_eff = m_i m_j / (m_i + m_j), and m_eff = m
# for a disk against a fix wall/gran wall (docs.lammps.org/pair_gran.html,
# fix_wall_gran.html). So Kn = k and gamma_n = eta / m_eff:
#   disk-disk  Kn = k,      gamma_n = eta / (m/2)
#   disk-wall  Kn = f k,    gamma_n = f eta / m       (f: vessel.wall_factor)
# and the tangential law alike: Kt = kt_over_k Kn, gamma_t = etat_over_eta gamma_n.
#
# The bottom: ours is y_b = A sin(omega t); LAMMPS's wiggle puts the wall at
# lo + A - A cos(omega t) from the start of the run, so lo = -A gives
# -A cos(omega t): our motion three quarters of a period on. The initial
# state is therefore dem's state after run.equilibrate, taken at the next
# time the bottom is at its lowest point (omega t = 3 pi/2 mod 2 pi), so that
# LAMMPS starts in the shaken steady state at the same phase: it times the
# same work as dem from its first step, and the equivalence check compares
# two trajectories from one state.
set -euo pipefail
export LC_ALL=C

die() { echo "bench: error: $*" >&2; exit 2; }
[[ $# -ge 3 ]] || die "usage: bench/lammps/params.sh DEM SCENE.ini DIR [--set SECTION.KEY=VALUE ...]"
dem=$1 scene=$2 dir=${3%/}
shift 3
[[ -x $dem ]] || die "$dem: not an executable (build first)"
[[ -d $dir ]] || die "$dir: no such directory"

describe=$("$dem" --describe "$@" "$scene")
# The start: the first time after run.equilibrate at which the bottom is at
# its lowest point.
start=$(awk '{ s[$1] = $2 } END {
    pi = atan2(0, -1); e = s["scene.run.equilibrate"]; om = s["scene.drive.omega"]
    if (!(om > 0 && s["scene.drive.amplitude"] > 0)) { printf "%.17g\n", e; exit }
    k = int(om * e / (2 * pi) - 0.75); if ((k + 0.75) * 2 * pi / om < e) ++k
    printf "%.17g\n", (k + 0.75) * 2 * pi / om }' <<< "$describe")
# The keys the peer needs; a multi-species scene has none of particles.*.
awk -v src="$scene" -v dir="$dir" -v start="$start" '
    { s[$1] = $2 }
    function get(k) {
        if (!(("scene." k) in s)) {
            printf "bench: error: %s: dem --describe gave no scene.%s (the LAMMPS peer takes one-species [particles] scenes only)\n", src, k > "/dev/stderr"
            exit 2
        }
        return s["scene." k]
    }
    END {
        pi = atan2(0, -1)
        n = get("particles.count"); d = get("particles.diameter"); m = get("particles.mass")
        k = get("contact.k"); eta = get("contact.eta"); f = get("vessel.wall_factor")
        mu = get("friction.mu") + 0
        # Echoed only with friction; without it the tangential terms are off anyway.
        ktk = mu > 0 ? get("friction.kt_over_k") : 2 / 7
        ete = mu > 0 ? get("friction.etat_over_eta") : 0.5
        a = get("drive.amplitude"); om = get("drive.omega"); lid = get("vessel.lid")
        meff = m / 2
        printf "# bench/lammps/params.sh from dem --describe of %s\n", src
        printf "variable N equal %d\n", n
        printf "variable diameter equal %s\n", d
        printf "variable mass equal %s\n", m
        printf "variable width equal %s\n", get("vessel.width")
        printf "variable g equal %s\n", get("gravity.g")
        printf "variable dt equal %s\n", get("derived.dt")
        printf "variable sample_every equal %d\n", get("run.sample_every")
        printf "variable equilibrate equal %s\n", get("run.equilibrate")
        printf "variable mu equal %s\n", get("friction.mu")
        printf "variable kn equal %s\n", k
        printf "variable kt equal %.17g\n", ktk * k
        printf "variable gamman equal %.17g\n", eta / meff
        printf "variable gammat equal %.17g\n", ete * eta / meff
        printf "variable kn_wall equal %.17g\n", f * k
        printf "variable kt_wall equal %.17g\n", ktk * f * k
        printf "variable gamman_wall equal %.17g\n", f * eta / m
        printf "variable gammat_wall equal %.17g\n", ete * f * eta / m
        printf "variable dampflag equal %d\n", (mu > 0 && ete > 0)
        # The Verlet skin of LAMMPS, one for all atoms: half a diameter, the
        # cap of ours (lib/dem/engine.cpp), unless the command line gives
        # another (-var skin: an index variable, which that overrides;
        # pipelines/bench.sh tries several).
        printf "variable skin index %.17g\n", 0.5 * d
        printf "variable amplitude equal %s\n", a
        printf "variable omega equal %s\n", om
        printf "variable y_lo equal -%s\n", a
        printf "variable y_hi string %s\n", lid == "none" ? "NULL" : sprintf("%.17g", -a + lid)
        wiggle = a > 0 && om > 0 ? sprintf("wiggle y %.17g %.17g", a, 2 * pi / om) : ""
        printf "variable bottom_wiggle string \"%s\"\n", wiggle
        # Side walls fixed in the lab, or moving with the bottom: a wiggle
        # along a wall plane only sets the wall velocity, as ours.
        printf "variable side_wiggle string \"%s\"\n", get("vessel.side_walls") == "moving" ? wiggle : ""
        printf "variable data string %s/init.data\n", dir
        # The time of the state in init.data (the --equilibrate of dem that made it).
        printf "variable dem_start equal %s\n", start
    }' <<< "$describe" > "$dir/params.lmp.tmp"

# dem's state at that time: the first frame of a one-step run from there.
frame=$("$dem" --format text --velocities --no-progress --equilibrate "$start" --sample-every 1 \
        --duration "$(awk '$1 == "scene.derived.dt" { print $2 }' <<< "$describe")" "$@" "$scene" 2>/dev/null |
        awk 'body && !done { print; done = 1 } $0 == "end_header" { body = 1 }')
[[ -n $frame ]] || die "$scene: dem wrote no frame"
awk -v src="$scene" -v frame="$frame" '
    { s[$1] = $2 }
    END {
        n = s["scene.particles.count"]; d = s["scene.particles.diameter"]; m = s["scene.particles.mass"]
        a = s["scene.drive.amplitude"]; om = s["scene.drive.omega"]; w = s["scene.vessel.width"]
        split(frame, v, " ")
        # Heights above the bottom kept, the vessel velocity taken out (both
        # all but zero at this phase; exact whatever the step rounding).
        dy = -a - v[2]; dvy = -a * om * cos(om * v[1])
        if (length(v) != 2 + 4 * n) {
            printf "bench: error: %s: the first frame has %d numbers, expected %d\n", src, length(v), 2 + 4 * n > "/dev/stderr"
            exit 1
        }
        top = 0
        for (p = 0; p < n; ++p) if (v[4 + 4 * p] > top) top = v[4 + 4 * p]
        printf "LAMMPS data file: the state of dem at t = %s for %s (bench/lammps/params.sh)\n\n", v[1], src
        printf "%d atoms\n1 atom types\n\n", n
        # A disk whose centre passes a LAMMPS wall plane is pushed through it
        # (the walls are two-sided), leaves the box and is counted as lost.
        printf "%.17g %.17g xlo xhi\n", -d, w + d
        printf "%.17g %.17g ylo yhi\n", -a - 2 * d, top + dy + 2 * d
        printf "-0.5 0.5 zlo zhi\n\nAtoms # sphere\n\n"
        # id type diameter density x y z; the mass is set in uniform.in.
        for (p = 0; p < n; ++p) printf "%d 1 %.17g 1 %s %.9g 0\n", p + 1, d, v[3 + 4 * p], v[4 + 4 * p] + dy
        printf "\nVelocities\n\n"
        for (p = 0; p < n; ++p) printf "%d %s %.9g 0 0 0 0\n", p + 1, v[5 + 4 * p], v[6 + 4 * p] + dvy
    }' <<< "$describe" > "$dir/init.data.tmp"
mv "$dir/init.data.tmp" "$dir/init.data"
mv "$dir/params.lmp.tmp" "$dir/params.lmp"
