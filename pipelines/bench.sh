#!/usr/bin/env bash
# The benchmarks of issue 7 (docs/performance.md): one line per figure with
# its target on stdout, and the same as a table in OUT/bench.tsv (figure,
# value, unit, target, pass, lammps_value, lammps_ratio). Where LAMMPS is
# installed (lmp), the dem figures are measured side by side with the LAMMPS
# peer (bench/lammps/uniform.in), at the fastest of several Verlet skins,
# and the ratio ours/LAMMPS is printed.
# Benchmarks, not tests: a missed target is reported, the exit status is 0.
#
# Usage: pipelines/bench.sh BIN OUT [FIGURE ...]   (from the source tree)
#   FIGURE: dem cellify pipe scaling memory cores campaign lammps-check
#   default: all but lammps-check (the LAMMPS equivalence check, ~3 min);
#   campaign (make -j2 against -j1 of the quick uniform campaign, ~12 min idle)
#   is left out when BENCH_CAMPAIGN=0. Before the first figure and after the
#   last, the machine's speed on every CPU (bench-clock: machine-before-cpuC,
#   machine-after-cpuC).
# Environment (defaults in brackets):
#   LMP [lmp if on PATH]        the LAMMPS binary; none: no LAMMPS runs
#   BENCH_CPU [0]               the CPU the one-core figures run on (dem and its
#                               LAMMPS peer, cellify, the dem of pipe, scaling),
#                               so that what they compare ran on the same core;
#                               none: wherever the kernel puts them
#   BENCH_REPEAT [3]            passes of the short figures; the best counts
#   DEM_STEPS [2000000]         steps of bench-dem per pass
#   LAMMPS_STEPS [500000]       steps of the LAMMPS peer per pass and skin
#   LAMMPS_SKINS [0.5 0.7 1 1.3]  the peer's Verlet skins tried in every pass, in
#                               diameters; its figure is the best pass at the skin
#                               whose median over the passes is the highest
#   PIPE_STEPS [1000000]        steps of dem alone and of dem | cellify
#   SCALING_SIZES [100 400 1600 6400], SCALING_WORK [1e8] particle-steps per size
#   MEMORY_STEPS [1000000 30000000]   the short and the long run
#   CHECK_TIME [1000], CHECK_EVERY [100]  lammps-check: time units per run, steps between frames
#   CAMPAIGN_PRESET [quick]     the campaign's PRESET (tiny: a try of the harness)
set -Eeuo pipefail
export LC_ALL=C
trap 'echo "bench: error: a step failed (line $LINENO); logs in ${out:-OUT}/logs" >&2' ERR

die() { echo "bench: error: $*" >&2; exit 2; }
[[ $# -ge 2 ]] || die "usage: pipelines/bench.sh BIN OUT [FIGURE ...]"
bin=${1%/} out=${2%/}
shift 2
scene=pipelines/scenes/uniform.ini
[[ -r $scene ]] || die "$scene: not found (run from the source tree)"
for t in dem cellify bedstats bench-dem bench-cellify bench-clock; do
    [[ -x $bin/$t ]] || die "$bin/$t: missing (build first)"
done
all=(dem cellify pipe scaling memory cores campaign)
[[ ${BENCH_CAMPAIGN:-1} == 0 ]] && all=(dem cellify pipe scaling memory cores)
figures=("$@")
[[ ${#figures[@]} -gt 0 ]] || figures=("${all[@]}")
for f in "${figures[@]}"; do
    [[ " dem cellify pipe scaling memory cores campaign lammps-check " == *" $f "* ]] ||
        die "unknown figure '$f' (dem cellify pipe scaling memory cores campaign lammps-check)"
done

lmp=${LMP:-$(command -v lmp || echo none)}
[[ $lmp == none || -x $(command -v "$lmp" || echo /nonexistent) ]] || die "LMP=$lmp: not an executable"
repeat=${BENCH_REPEAT:-3}
dem_steps=${DEM_STEPS:-2000000}
lammps_steps=${LAMMPS_STEPS:-500000}
read -r -a lammps_skins <<< "${LAMMPS_SKINS:-0.5 0.7 1 1.3}"
[[ ${#lammps_skins[@]} -gt 0 ]] || die "LAMMPS_SKINS: no skin"
pipe_steps=${PIPE_STEPS:-1000000}
read -r -a sizes <<< "${SCALING_SIZES:-100 400 1600 6400}"
scaling_work=${SCALING_WORK:-1e8}
read -r mem_short mem_long <<< "${MEMORY_STEPS:-1000000 30000000}"
check_time=${CHECK_TIME:-1000}
check_every=${CHECK_EVERY:-100}
preset=${CAMPAIGN_PRESET:-quick}
cpu=${BENCH_CPU:-0}
# The CPUs this process may run on ("0-1,3" as taskset prints them), one a word.
cpus=$(taskset -cp $$ | sed 's/.*: //' | tr ',' '\n' |
       awk -F- '{ for (c = $1; c <= ($2 == "" ? $1 : $2); c++) printf "%d ", c }')
[[ $cpu == none || " $cpus" == *" $cpu "* ]] || die "BENCH_CPU=$cpu: not one of the CPUs this process may use ($cpus)"
# on CPU COMMAND...: COMMAND pinned to CPU (none: not pinned).
on() {
    local c=$1
    shift
    if [[ $c == none ]]; then "$@"; else taskset -c "$c" "$@"; fi
}

mkdir -p "$out/logs"
describe=$("$bin/dem" --describe "$scene")
key() { awk -v k="scene.$1" '$1 == k { print $2 }' <<< "$describe"; }
dt=$(key derived.dt)
[[ -n $dt ]] || die "no scene.derived.dt from $bin/dem --describe $scene"
duration_of() { awk -v n="$1" -v dt="$dt" 'BEGIN { printf "%.17g\n", n * dt }'; }

tsv=$out/bench.tsv
printf 'figure\tvalue\tunit\ttarget\tpass\tlammps_value\tlammps_ratio\n' > "$tsv.tmp"
# record FIGURE VALUE UNIT TARGET [LAMMPS_VALUE]: one line on stdout, one row
# in the table. TARGET: ">= X", "<= X", "X .. Y" or "-" (no target: info);
# the ratio is ours / LAMMPS.
record() {
    local figure=$1 value=$2 unit=$3 target=$4 peer=${5:-nan}
    awk -v f="$figure" -v v="$value" -v u="$unit" -v t="$target" -v p="$peer" -v tsv="$tsv.tmp" 'BEGIN {
        n = split(t, w, " ")
        if (t == "-") pass = "info"
        else if (w[1] == ">=") pass = v + 0 >= w[2] + 0 ? "pass" : "FAIL"
        else if (w[1] == "<=") pass = v + 0 <= w[2] + 0 ? "pass" : "FAIL"
        else if (n == 3 && w[2] == "..") pass = v + 0 >= w[1] + 0 && v + 0 <= w[3] + 0 ? "pass" : "FAIL"
        else { print "bench: error: bad target \"" t "\" of " f > "/dev/stderr"; exit 2 }
        ratio = p == "nan" || p + 0 == 0 ? "nan" : sprintf("%.3g", v / p)
        line = sprintf("bench: %-26s %10.4g %-20s", f, v, u)
        if (t != "-") line = line sprintf(" target %-13s %s", t, pass)
        if (p != "nan") line = line sprintf("   LAMMPS %.4g, ours/LAMMPS %s", p, ratio)
        print line
        printf "%s\t%.6g\t%s\t%s\t%s\t%s\t%s\n", f, v, u, t, pass, p, ratio >> tsv
    }'
}
# seconds COMMAND...: runs COMMAND and sets `elapsed` to its wall time, so
# that the caller's redirections are COMMAND's alone; COMMAND's status.
seconds() {
    local t0=$EPOCHREALTIME rc=0
    "$@" || rc=$?
    elapsed=$(awk -v a="$t0" -v b="$EPOCHREALTIME" 'BEGIN { printf "%.6f\n", b - a }')
    return "$rc"
}
min() { tr ' ' '\n' | awk 'NF && (m == "" || $1 < m) { m = $1 } END { print m }'; }
max() { tr ' ' '\n' | awk 'NF && (m == "" || $1 > m) { m = $1 } END { print m }'; }
sum() { tr ' ' '\n' | awk 'NF { s += $1 } END { print s }'; }
mean() { tr ' ' '\n' | awk 'NF { s += $1; n++ } END { print s / n }'; }
median() {
    tr ' ' '\n' | awk 'NF' | sort -g |
        awk '{ r[++n] = $1 } END { print n % 2 ? r[(n + 1) / 2] : (r[n / 2] + r[n / 2 + 1]) / 2 }'
}
ratio() { awk -v a="$1" -v b="$2" 'BEGIN { print a / b }'; }  # ratio A B: A / B
# span FROM FILE...: seconds from FROM's last modification to the latest of the FILEs'.
span() { stat -c %.3Y "$@" | awk 'NR == 1 { a = $1; next } $1 > b { b = $1 } END { print b - a }'; }

# failed WHAT LOG: the end of LOG and a message; fatal.
failed() {
    tail -n 5 "$2" >&2
    echo "bench: error: $1 failed, log $2" >&2
    exit 1
}
# own_make LOG ARGS...: make -f Makefile.pipeline ARGS in the build of BIN,
# a make of its own (not the jobserver of a make above), output in LOG.
own_make() {
    local log=$1
    shift
    env -u MAKEFLAGS -u MFLAGS -u MAKELEVEL make -f Makefile.pipeline BUILD="${bin%/bin}" "$@" > "$log" 2>&1 ||
        failed "make $*" "$log"
}

# ---------------------------------------------------------------- LAMMPS
# peer_setup DIR [--set ...]: the peer's parameters and initial state for
# the scene in DIR, and DIR/null.bin, a link to /dev/null (LAMMPS writes a
# binary dump only to a name ending in .bin).
peer_setup() {
    local dir=$1
    shift
    mkdir -p "$dir"
    ln -sfn /dev/null "$dir/null.bin"
    bench/lammps/params.sh "$bin/dem" "$scene" "$dir" "$@"
}
# peer DIR -var NAME VALUE...: one run of the peer set up in DIR, log
# DIR/log.lammps; a failure is fatal, a lost disk a warning.
peer() {
    local dir=$1
    shift
    OMP_NUM_THREADS=1 on "$cpu" "$lmp" -nocite -screen none -log "$dir/log.lammps" -in bench/lammps/uniform.in \
        -var params "$dir/params.lmp" "$@" || failed LAMMPS "$dir/log.lammps"
    awk '/^lammps-peer: atoms/ && $3 != $5 {
        printf "bench: warning: LAMMPS lost %d of %d disks (%s)\n", $5 - $3, $5, FILENAME > "/dev/stderr" }' "$dir/log.lammps"
}
# peer_pass DIR SKIN: steps/s of one pass of the peer set up in DIR
# (peer_setup) with a Verlet skin of SKIN diameters, lammps_steps steps,
# binary dump to /dev/null every sample_every steps.
peer_pass() {
    peer "$1" -var steps "$lammps_steps" -var dump "$1/null.bin" \
        -var skin "$(awk -v s="$2" -v d="$(key particles.diameter)" 'BEGIN { printf "%.17g\n", s * d }')"
    awk '/^Performance:/ { for (k = 2; k <= NF; k++) if ($k == "timesteps/s") r = $(k - 1) } END { print r }' \
        "$1/log.lammps"
}

# ---------------------------------------------------------------- figures
# The machine's speed on every CPU (bench-clock: dependent additions per
# second, about the clock rate), before the figures and after them: this
# virtual machine's speed drifts by tens of per cent within minutes, and a
# figure missed in a slow call is told from a slower engine by these
# (docs/performance.md).
machine() {
    local c rate
    for c in $cpus; do
        rate=$(on "$c" "$bin/bench-clock" | awk '$1 == "clock" { print $2 / 1e9 }')
        [[ -n $rate ]] || die "$bin/bench-clock printed no rate"
        record "machine-$1-cpu$c" "$rate" "1e9 additions/s" -
    done
}

# peer_skins VARIANT RATES: of "SKIN RATE" lines, one a pass and skin, a
# row for each skin of lammps_skins (its best pass, and its median), and
# peer_top set to "SKIN BEST" of the skin whose median is the highest (the
# first of equals).
peer_skins() {
    local s here best med top_med=""
    peer_top=""
    for s in "${lammps_skins[@]}"; do
        here=$(awk -v s="$s" '$1 == s { print $2 }' <<< "$2")
        best=$(max <<< "$here") med=$(median <<< "$here")
        record "lammps-$1-skin-$s" "$best" "steps/s (median $med)" -
        if [[ -z $peer_top ]] || awk -v a="$med" -v b="$top_med" 'BEGIN { exit !(a > b) }'; then
            peer_top="$s $best" top_med=$med
        fi
    done
}
# dem on the uniform scene, one core, binary stream to /dev/null every
# sample_every steps (bench-dem: frictionless and mu = 0.5). The peer runs
# at every skin of lammps_skins in every pass: a LAMMPS user would pick the
# skin that runs fastest, and which one that is depends on the variant and
# the machine (docs/performance.md, session 24).
fig_dem() {
    local r s free="" fric="" peer_free="" peer_fric="" lf=$out/lammps/frictionless lm=$out/lammps/friction
    local skin_free="nan nan" skin_fric="nan nan" peer_top
    if [[ $lmp != none ]]; then  # the same two variants as bench-dem
        peer_setup "$lf" --set friction.mu=0
        peer_setup "$lm" --set friction.mu=0.5
    fi
    # Ours and the peer's passes alternate, so that the best of each comes
    # from the same minutes of a machine whose speed drifts.
    for ((r = 1; r <= repeat; r++)); do
        on "$cpu" "$bin/bench-dem" "$scene" "$dem_steps" > "$out/logs/bench-dem.log" 2> "$out/logs/bench-dem.err"
        free="$free $(awk '$2 == "frictionless" { for (k = 3; k <= NF; k++) if ($k == "steps/s") print $(k - 1) }' "$out/logs/bench-dem.log")"
        fric="$fric $(awk '$2 == "friction" { for (k = 3; k <= NF; k++) if ($k == "steps/s") print $(k - 1) }' "$out/logs/bench-dem.log")"
        if [[ $lmp != none ]]; then
            for s in "${lammps_skins[@]}"; do
                peer_free="$peer_free"$'\n'"$s $(peer_pass "$lf" "$s")"
                peer_fric="$peer_fric"$'\n'"$s $(peer_pass "$lm" "$s")"
            done
        fi
    done
    # The peer's skin: the one whose median over the passes is the highest;
    # its figure, its best pass there, as ours is our best pass.
    if [[ $lmp != none ]]; then
        peer_skins frictionless "$peer_free"
        skin_free=$peer_top
        peer_skins friction "$peer_fric"
        skin_fric=$peer_top
    fi
    record dem-frictionless "$(max <<< "$free")" steps/s ">= 1.0e6" "${skin_free#* }"
    record dem-friction "$(max <<< "$fric")" steps/s ">= 0.7e6" "${skin_fric#* }"
    if [[ $lmp != none ]]; then
        record lammps-skin-frictionless "${skin_free% *}" "d (the peer's)" -
        record lammps-skin-friction "${skin_fric% *}" "d (the peer's)" -
    fi
}

fig_cellify() {
    local rate
    rate=$(on "$cpu" "$bin/bench-cellify" | awk '{ for (k = 2; k <= NF; k++) if ($k == "particle-frames/s") print $(k - 1) }')
    record cellify "$rate" particle-frames/s ">= 3e8"
}

# dem_alone CPU LOG: dem on the scene as the campaign runs it (friction),
# pipe_steps steps, pinned to CPU, stream to /dev/null, stderr to LOG.
dem_alone() {
    on "$1" "$bin/dem" --no-progress --equilibrate 0 --duration "$(duration_of "$pipe_steps")" "$scene" > /dev/null 2> "$2"
}

# dem alone and dem | cellify as the campaign runs them (real processes,
# the scene as it is: friction), the best of `repeat` passes of each. And
# the CPU time of each side of the pipe (/usr/bin/time, the mean of the
# passes): what the pipe costs beyond dem's user time (dem's system time,
# cellify's user and system time), and the -j1/-j2 speed-up that leaves for
# runs side by side on two equal CPUs: with -j1 all of it but dem's system
# time runs on the idle CPU, with -j2 it takes time from the other run.
fig_pipe() {
    local d r alone="" piped="" du ds cu cs b c beyond="" ceiling=""
    [[ -x /usr/bin/time ]] || die "/usr/bin/time: missing (Debian package time; scripts/install-deps installs it)"
    d=$(duration_of "$pipe_steps")
    dem_cellify() {
        on "$cpu" /usr/bin/time -f '%U %S' -o "$out/logs/pipe-dem.cpu" \
            "$bin/dem" --no-progress --equilibrate 0 --duration "$d" "$scene" 2> "$out/logs/pipe-dem.log" |
            /usr/bin/time -f '%U %S' -o "$out/logs/pipe-cellify.cpu" \
                "$bin/cellify" --blocks 32 > /dev/null 2> "$out/logs/pipe-cellify.log"
    }
    for ((r = 1; r <= repeat; r++)); do
        seconds dem_alone "$cpu" "$out/logs/pipe-dem.log"
        alone="$alone $elapsed"
        seconds dem_cellify
        piped="$piped $elapsed"
        read -r du ds < <(tail -n 1 "$out/logs/pipe-dem.cpu")
        read -r cu cs < <(tail -n 1 "$out/logs/pipe-cellify.cpu")
        read -r b c < <(awk -v du="$du" -v ds="$ds" -v cu="$cu" -v cs="$cs" \
            'BEGIN { print 100 * (ds + cu + cs) / du, (du + ds) / ((du + ds + cu + cs) / 2) }')
        beyond="$beyond $b" ceiling="$ceiling $c"
    done
    alone=$(min <<< "$alone") piped=$(min <<< "$piped")
    record pipe-dem-alone "$alone" s -
    record pipe-dem-cellify "$piped" s -
    record pipe-overhead "$(awk -v a="$alone" -v p="$piped" 'BEGIN { print 100 * (p / a - 1) }')" "% more wall time" "<= 15"
    record pipe-cpu-beyond-dem "$(mean <<< "$beyond")" "% of dem's user time" -
    record pipe-ceiling-j1/j2 "$(mean <<< "$ceiling")" speed-up -
}

# The work of the timed part of a scaling run: its disk-disk and wall
# contacts per disk and step and its steps per list build, from dem's
# summaries of the last full and base runs in LOG (the same at every pass:
# a run is deterministic), whose totals differ by the timed part.
timed_work() {
    grep '^dem: ' "$1" | tail -n 2 | awk '
        { steps[NR] = $2
          for (i = 3; i < NF; i++) {
              if ($(i + 1) == "neighbour-list") builds[NR] = $i
              if ($(i + 1) == "disk-disk") pairs[NR] = $i
              if ($(i + 1) == "wall" && $(i + 2) == "contacts") walls[NR] = $i
          } }
        END {
            if (NR != 2) exit 1
            for (r = 1; r <= 2; r++) if (pairs[r] == "" || walls[r] == "" || builds[r] == "") exit 1
            d = steps[1] - steps[2]
            if (d <= 0 || builds[1] <= builds[2]) exit 1
            printf "%.4g %.4g %.4g\n", (pairs[1] * steps[1] - pairs[2] * steps[2]) / d,
                (walls[1] * steps[1] - walls[2] * steps[2]) / d, d / (builds[1] - builds[2])
        }'
}

# Cost per particle-step for wider vessels of the same depth: width and
# particle count scaled together (the lattice start has as many rows), the
# grid widened with them. Each size does about the same work (what it does,
# contacts and list builds, is recorded beside its cost); the cost of a
# run after 2 time units of landing is the difference of two runs (with and
# without the timed part), so neither start-up nor landing counts.
fig_scaling() {
    local n0 w0 ell n w steps sets first="" last="" ns t_full t_base r k pairs walls per_build
    local -a best
    n0=$(key particles.count) w0=$(key vessel.width) ell=$(key cells.ell)
    # The passes go round the sizes, so that a slow spell of the machine
    # (its speed drifts by 10-30 % within minutes) falls on every size's
    # passes alike rather than on all of one size's.
    for ((r = 1; r <= repeat; r++)); do
        for k in "${!sizes[@]}"; do
            n=${sizes[k]}
            w=$(awk -v n="$n" -v n0="$n0" -v w0="$w0" 'BEGIN { printf "%.17g\n", w0 * n / n0 }')
            sets=(--set "particles.count=$n" --set "vessel.width=$w"
                  --set "cells.nx=$(awk -v w="$w" -v l="$ell" 'BEGIN { printf "%d\n", w / l + 0.5 }')")
            steps=$(awk -v work="$scaling_work" -v n="$n" 'BEGIN { printf "%d\n", work / n }')
            seconds on "$cpu" "$bin/dem" --no-progress "${sets[@]}" --equilibrate 2 --duration "$(duration_of "$steps")" \
                "$scene" > /dev/null 2> "$out/logs/scaling-$n.log"
            t_full=$elapsed
            seconds on "$cpu" "$bin/dem" --no-progress "${sets[@]}" --equilibrate 2 --duration "$dt" \
                "$scene" > /dev/null 2>> "$out/logs/scaling-$n.log"
            t_base=$elapsed
            best[k]="${best[k]:-} $(awk -v a="$t_full" -v b="$t_base" -v s="$steps" -v n="$n" 'BEGIN { print 1e9 * (a - b) / (s * n) }')"
        done
    done
    for k in "${!sizes[@]}"; do
        ns=$(min <<< "${best[k]}")
        record "scaling-${sizes[k]}" "$ns" ns/particle-step -
        read -r pairs walls per_build < <(timed_work "$out/logs/scaling-${sizes[k]}.log") ||
            failed "reading the work of scaling-${sizes[k]}" "$out/logs/scaling-${sizes[k]}.log"
        record "scaling-${sizes[k]}-contacts" "$pairs" disk-disk/disk-step -
        record "scaling-${sizes[k]}-wall-contacts" "$walls" wall/disk-step -
        record "scaling-${sizes[k]}-steps/build" "$per_build" steps -
        [[ -n $first ]] || first=$ns
        last=$ns
    done
    # Flat: O(N) within +-25 % from the smallest to the largest bed.
    record "scaling-${sizes[-1]}/${sizes[0]}" "$(ratio "$last" "$first")" ratio "0.75 .. 1.25"
}

# Max RSS of dem (the scene as the campaign runs it) for a short and a long
# run: the state is fixed-size, nothing may grow with the run length.
fig_memory() {
    local s rss=()
    [[ -x /usr/bin/time ]] || die "/usr/bin/time: missing (Debian package time; scripts/install-deps installs it)"
    for s in "$mem_short" "$mem_long"; do
        /usr/bin/time -f %M -o "$out/logs/memory-$s.rss" "$bin/dem" --no-progress --equilibrate 0 \
            --duration "$(duration_of "$s")" "$scene" > /dev/null 2> "$out/logs/memory-$s.log"
        rss+=("$(tail -n 1 "$out/logs/memory-$s.rss")")
        record "memory-rss-$s-steps" "${rss[-1]}" kB -
    done
    record memory-long/short "$(ratio "${rss[1]}" "${rss[0]}")" ratio "<= 1.05"
}

# The same dem run (the scene as the campaign runs it, pipe_steps steps)
# pinned to each CPU in turn, the best of `repeat` passes each. The CPUs of
# a virtual machine need not be equal (on the one of docs/performance.md
# one runs dem ~20 % slower than the other), and that bounds the campaign's
# speed-up: -j1 at best runs on the fastest CPU, -j2 on all, so no -j1/-jN
# can exceed the sum of the rates over the fastest (the ceiling, info).
# Then the same run on every CPU at once, one each: CPUs that share a core,
# or the host's caches, slow each other down, which their rates alone do
# not show; the sum of those rates over the fastest alone is the ceiling
# that runs side by side have (the best of the passes, info).
fig_cores() {
    local c r best rates="" total fastest together totals=""
    for c in $cpus; do
        best=""
        for ((r = 1; r <= repeat; r++)); do
            seconds dem_alone "$c" "$out/logs/cores-$c.log"
            best="$best $elapsed"
        done
        rates="$rates $(ratio "$pipe_steps" "$(min <<< "$best")")"
        record "cores-cpu$c" "${rates##* }" steps/s -
    done
    fastest=$(max <<< "$rates")
    total=$(sum <<< "$rates")
    record cores-slowest/fastest "$(ratio "$(min <<< "$rates")" "$fastest")" ratio -
    record "cores-ceiling-j1/j$(wc -w <<< "$cpus")" "$(ratio "$total" "$fastest")" speed-up -
    for ((r = 1; r <= repeat; r++)); do
        rm -f "$out"/logs/cores-together-*.s
        for c in $cpus; do
            (seconds dem_alone "$c" "$out/logs/cores-together-$c.log" && echo "$elapsed" > "$out/logs/cores-together-$c.s") &
        done
        wait
        together=""
        for c in $cpus; do
            [[ -s $out/logs/cores-together-$c.s ]] || failed "cores: dem on CPU $c beside the others" "$out/logs/cores-together-$c.log"
            together="$together $(ratio "$pipe_steps" "$(cat "$out/logs/cores-together-$c.s")")"
        done
        totals="$totals $(sum <<< "$together")"
    done
    record "cores-together-ceiling-j1/j$(wc -w <<< "$cpus")" \
        "$(ratio "$(max <<< "$totals")" "$fastest")" speed-up -
}

# The quick uniform campaign from scratch with JOBS=2 and JOBS=1, each in a
# private OUT. Wall time of the whole make: build check, plan (a short
# measured run), runs, analysis and figures.
fig_campaign() {
    local j t2 t1
    [[ $bin == */bin && -f ${bin%/bin}/CMakeCache.txt ]] || die "campaign: $bin is not BUILD/bin of a CMake build"
    # The campaign's own `build` step, done first so that no compile is timed.
    own_make "$out/logs/campaign-build.log" build
    for j in 2 1; do
        rm -rf "$out/campaign-j$j"
        echo "bench: campaign: make -f Makefile.pipeline uniform PRESET=$preset JOBS=$j (quick: minutes)" >&2
        seconds own_make "$out/logs/campaign-j$j.log" uniform PRESET="$preset" JOBS=$j OUT="$out/campaign-j$j"
        [[ $j == 2 ]] && t2=$elapsed || t1=$elapsed
    done
    record "campaign-$preset-j2" "$t2" s -
    record "campaign-$preset-j1" "$t1" s -
    record campaign-j1/j2 "$(ratio "$t1" "$t2")" speed-up ">= 1.8"
    # The two phases of runs apart: the baseline's runs (as many as
    # replicas, side by side from the plan on: the phase waits for the
    # slower CPU) and the probe runs (many: make keeps both CPUs busy).
    local phase from runs
    for phase in base:plan.mk probes:flow.tsv; do
        from=${phase#*:} phase=${phase%%:*} runs=${phase%s}
        record "campaign-$phase-j1/j2" "$(ratio "$(span "$out/campaign-j1/$from" "$out/campaign-j1/$runs"/*.counts)" \
            "$(span "$out/campaign-j2/$from" "$out/campaign-j2/$runs"/*.counts)")" speed-up -
    done
}

# The LAMMPS peer against dem on the same physics: both start from dem's
# state after run.equilibrate (bench/lammps/params.sh) and run check_time
# time units; bedstats reads both trajectories (LAMMPS's converted to ours).
# Figures: mean height above the bottom, <vx^2>, and vy(centre) - vy(walls),
# ours and LAMMPS's, each with its standard error.
fig_lammps_check() {
    [[ $lmp != none ]] || die "lammps-check: no LAMMPS (install the Debian package lammps, or set LMP)"
    local variant sets dir steps start o oe l le
    for variant in frictionless friction; do
        [[ $variant == frictionless ]] && sets=(--set friction.mu=0) || sets=(--set friction.mu=0.5)
        dir=$out/lammps/check-$variant
        peer_setup "$dir" "${sets[@]}"
        steps=$(awk -v t="$check_time" -v dt="$dt" -v k="$check_every" 'BEGIN { printf "%d\n", int(t / dt / k) * k }')
        start=$(awk '$1 == "variable" && $2 == "dem_start" { print $4 }' "$dir/params.lmp")
        "$bin/dem" --no-progress --velocities "${sets[@]}" --equilibrate "$start" --sample-every "$check_every" \
            --duration "$(duration_of "$steps")" "$scene" 2> "$out/logs/check-$variant-dem.log" |
            "$bin/bedstats" > "$dir/ours.tsv" 2>> "$out/logs/check-$variant-dem.log"
        peer "$dir" -var steps "$steps" -var dump "$dir/null.bin" -var check "$dir/check.dump" -var check_every "$check_every"
        lammps_trajectory "$dir/check.dump" "$dir/params.lmp" | "$bin/bedstats" > "$dir/lammps.tsv" 2> "$out/logs/check-$variant-lammps.log"
        rm -f "$dir/check.dump"
        local q unit
        for q in height:d vx2:d^2/t^2 vy_centre_minus_walls:d/t; do
            unit=${q#*:} q=${q%%:*}
            # bedstats' header: NAME_mean and NAME_err, or NAME and NAME_err
            read -r o oe l le < <(awk -v k="$q" '
                ($2 == k "_mean" || $2 == k) { m[FILENAME] = $3 } $2 == k "_err" { e[FILENAME] = $3 }
                END { print m[ARGV[1]], e[ARGV[1]], m[ARGV[2]], e[ARGV[2]] }' "$dir/ours.tsv" "$dir/lammps.tsv")
            record "check-$variant-$q" "$o" "$(awk -v o="$o" -v oe="$oe" -v l="$l" -v le="$le" -v u="$unit" 'BEGIN {
                printf "%s (+-%.2g; LAMMPS +-%.2g; %.1f sigma apart)", u, oe, le, (o - l) / sqrt(oe * oe + le * le) }')" - "$l"
        done
    done
}

# lammps_trajectory DUMP PARAMS: LAMMPS's text dump (id x y vx vy, sorted)
# as our text trajectory stream (docs/formats/trajectory.md), the bottom at
# y_lo + A (1 - cos(omega t)) as the wiggle puts it.
lammps_trajectory() {
    local frames
    frames=$(grep -c '^ITEM: TIMESTEP' "$1")
    awk -v frames="$frames" '
        FNR == NR { if ($1 == "variable") p[$2] = $4; next }
        FNR == 1 {
            n = p["N"]; dt = p["dt"]; a = p["amplitude"]; om = p["omega"]
            print "vibrotemp-trajectory 1\nformat text\nparticles " n
            print "species all " n " " p["diameter"] / 2 " " p["mass"]
            print "mass " p["mass"] "\ngravity " p["g"]
            printf "sample_dt %.17g\n", dt * p["check_every"]
            print "frames " frames "\nframe_fields t y_bottom\nparticle_fields x y vx vy\nwidth " p["width"]
            print "program lammps-peer bench/lammps/uniform.in\nend_header"
        }
        $0 == "ITEM: TIMESTEP" { getline step; t = step * dt; next }
        $0 == "ITEM: NUMBER OF ATOMS" { getline count; if (count != n) { print "bench: error: LAMMPS lost disks; cannot convert" > "/dev/stderr"; exit 1 }; next }
        /^ITEM: ATOMS/ {
            printf "%.17g %.17g", t, p["y_lo"] + a * (1 - cos(om * t))
            for (k = 0; k < n; ++k) { getline; printf " %s %s %s %s", $2, $3, $4, $5 }
            printf "\n"
        }' <(cat "$2"; echo "variable check_every equal $check_every") "$1"
}

echo "bench: figures ${figures[*]}; LAMMPS: $lmp; $repeat passes of the short ones (indicative on a loaded machine)" >&2
machine before
for f in "${figures[@]}"; do
    case $f in
    lammps-check) fig_lammps_check ;;
    *) "fig_$f" ;;
    esac
done
machine after
mv "$tsv.tmp" "$tsv"
echo "bench: table $tsv" >&2
