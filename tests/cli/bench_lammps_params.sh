#!/bin/bash
# The LAMMPS peer's parameters (bench/lammps/params.sh, docs/performance.md):
# k and eta converted to LAMMPS's per-unit-mass damping (gamma_n = eta/m_eff,
# m_eff = m/2 disk-disk, m disk-wall), dem's state as the data file, a
# multi-species scene refused. Where lmp is installed, the input runs a few
# steps without losing a disk. Not a benchmark: nothing is timed.
source "$2/tests/support/cli-test.sh" "$@"
params=$SRC/bench/lammps/params.sh
scene=$SRC/pipelines/scenes/uniform.ini

mkdir "$scratch/fric" "$scratch/free"
"$params" "$BIN/dem" "$scene" "$scratch/fric"
"$params" "$BIN/dem" "$scene" "$scratch/free" --set friction.mu=0 --set contact.eta=4
val() { awk -v k="$2" '$1 == "variable" && $2 == k { print $4 }' "$1/params.lmp"; }
expect() {
    awk -v a="$(val "$1" "$2")" -v b="$3" 'BEGIN { exit !(a != "" && (a - b) ^ 2 <= 1e-20 * b ^ 2) }' ||
        fail "$1: $2 = '$(val "$1" "$2")', expected $3"
}
# uniform.ini: k = 3000, eta = 6, wall factor 2, mu = 0.5, k_t = 2/7 k, eta_t = eta/2
expect "$scratch/fric" kn 3000
expect "$scratch/fric" gamman 12
expect "$scratch/fric" kn_wall 6000
expect "$scratch/fric" gamman_wall 12
expect "$scratch/fric" kt "$(awk 'BEGIN { printf "%.17g", 3000 * 2 / 7 }')"
expect "$scratch/fric" gammat 6
expect "$scratch/fric" gammat_wall 6
expect "$scratch/fric" mu 0.5
expect "$scratch/fric" dampflag 1
expect "$scratch/fric" y_lo -4.11
expect "$scratch/free" gamman 8
expect "$scratch/free" gamman_wall 8
expect "$scratch/free" mu 0
expect "$scratch/free" dampflag 0
dt=$("$BIN/dem" --describe "$scene" | awk '$1 == "scene.derived.dt" { print $2 }')
expect "$scratch/fric" dt "$dt"
grep -q '^variable side_wiggle string ""$' "$scratch/fric/params.lmp" || fail "fixed side walls got a wiggle"
grep -q '^variable bottom_wiggle string "wiggle y ' "$scratch/fric/params.lmp" || fail "the bottom has no wiggle"
# The skin: half a diameter, an index variable, so that a -var skin of the
# command line (pipelines/bench.sh tries several) overrides it.
grep -q '^variable skin index 0.5$' "$scratch/fric/params.lmp" ||
    fail "skin: '$(grep 'variable skin' "$scratch/fric/params.lmp")', expected an index variable of 0.5"

# The data file: 100 atoms, at the lowest point of the bottom (y_lo + r at
# the least, give or take an overlap), velocities in the vessel frame.
data=$scratch/fric/init.data
grep -q '^100 atoms$' "$data" || fail "init.data: not 100 atoms"
atoms=$(awk '/^Atoms/ { on = 1; next } /^Velocities/ { on = 0 } on && NF == 7 { n++ } END { print n }' "$data")
[[ $atoms == 100 ]] || fail "init.data: $atoms atom lines"
awk '/^Atoms/ { on = 1; next } /^Velocities/ { on = 0 } on && NF == 7 && ($5 < 0 || $5 > 11 || $6 < -5.5) { bad++ }
     END { exit bad > 0 }' "$data" || fail "init.data: a disk outside the vessel"

# One species only.
mkdir "$scratch/seg"
rc=0
"$params" "$BIN/dem" "$SRC/pipelines/scenes/segregated.ini" "$scratch/seg" 2> "$scratch/err" || rc=$?
[[ $rc == 2 ]] || fail "segregated.ini: exit $rc, expected 2"
grep -q 'bench: error: .*one-species' "$scratch/err" || fail "segregated.ini: $(cat "$scratch/err")"

if command -v lmp > /dev/null; then
    for v in fric free; do
        ln -s /dev/null "$scratch/$v/null.bin"
        OMP_NUM_THREADS=1 lmp -nocite -screen none -log "$scratch/$v/log" -in "$SRC/bench/lammps/uniform.in" \
            -var params "$scratch/$v/params.lmp" -var steps 2000 -var dump "$scratch/$v/null.bin" ||
            fail "lmp on $v: $(tail -n 3 "$scratch/$v/log")"
        grep -q '^lammps-peer: atoms 100 of 100$' "$scratch/$v/log" || fail "lmp on $v lost disks: $(grep lammps-peer "$scratch/$v/log")"
        grep -q '^neighbor 0.5 bin$' "$scratch/$v/log" || fail "lmp on $v: not params.lmp's skin of 0.5"
    done
    OMP_NUM_THREADS=1 lmp -nocite -screen none -log "$scratch/skin.log" -in "$SRC/bench/lammps/uniform.in" \
        -var params "$scratch/fric/params.lmp" -var steps 10 -var dump "$scratch/fric/null.bin" -var skin 1.3 ||
        fail "lmp with -var skin 1.3: $(tail -n 3 "$scratch/skin.log")"
    grep -q '^neighbor 1.3 bin$' "$scratch/skin.log" || fail "-var skin 1.3 did not set the skin: $(grep '^neighbor' "$scratch/skin.log")"
    echo "ok: parameters, data file, refusal; lmp runs both variants, at params.lmp's skin and at one given"
else
    echo "ok: parameters, data file, refusal (no lmp: the input was not run)"
fi
