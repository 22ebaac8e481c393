#!/usr/bin/env bash
# The convergence campaign: three reports, each a table, a log-log figure and
# a section of OUT/convergence.md saying what a user should conclude
# (docs/convergence.md explains them):
# 1. statistical error against run time: the standard error of T (one force)
#    and of Teff (all forces) for six cells of the uniform scene against the
#    simulated time per run and the core-seconds it costs, from the disjoint
#    stretches of K blocks of long runs; the fitted exponent beside -1/2 and
#    the run time needed for 10 %, 5 % and 1 % of Teff in a typical cell;
# 2. sampling interval: T and Teff for sample_every = 1, 2, 5, 10, 20 steps,
#    the same seeds and simulated time (so every run sees the same
#    trajectory), their shifts from sample_every = 1 with a paired
#    jackknife error, and the cellify cost of each interval;
# 3. discretisation error against cost: bench-discretisation for
#    steps_per_contact 10 ... 400.
# Writes OUT/convergence-{time,exponents,planner,sampling,dt}.tsv,
# OUT/fig/convergence-{time,sampling,dt}.png, OUT/convergence.md; the runs'
# counts and logs stay in OUT/convergence/. Exits 1 if a run or a stage fails.
# Usage: pipelines/convergence.sh BIN OUT MODE   (MODE: full | reduced | smoke; run from the source tree)
#   full:    the paper scene (friction), 5 runs of 20000 time units, the campaign's forces
#   reduced: the CI version (frictionless, 3 runs of 2000), under a minute on 2 cores
#   smoke:   reduced at about 1/7 of its steps, for the sanitizer build's test: every stage
#            and table, too short for the statistics to mean anything
set -Eeuo pipefail
unset LC_ALL
export LC_NUMERIC=C
trap 'echo "convergence: error: a step failed (line $LINENO); logs in ${w:-OUT/convergence}/logs" >&2' ERR

die() { echo "convergence: error: $*" >&2; exit 2; }
[[ $# -eq 3 ]] || die "usage: convergence.sh BIN OUT MODE (full, reduced or smoke), found $# arguments"
bin=$1 out=${2%/} mode=$3
scene=pipelines/scenes/uniform.ini
[[ -r $scene ]] || die "$scene: not found (run from the source tree)"
for t in dem probe cellify einstein extrap bench-discretisation; do
    [[ -x $bin/$t ]] || die "$bin/$t: missing (build first)"
done
[[ $out != *"'"* && $PWD != *"'"* ]] || die "$out: a path with a single quote cannot be passed to gnuplot"

# The six probed cells are one probe group of the campaign (cells 3 apart in
# the region 4..8 x 3..9): bottom, middle and top of the bed. T is reported
# at t_force, Teff from all forces.
cells="5,3 8,3 5,6 8,6 5,9 8,9"
jobs_max=2
equilibrate=50
case $mode in
full)
    sets=()
    forces="0.1 0.2 0.4 0.5" t_force=0.5
    duration=20000 blocks=128                 # report 1: per run
    s_duration=2000 s_blocks=32 cost_frames=100000   # report 2
    bench_opts=(--phases 1024 --gas-time 400 --gas-seeds 4 --timing-steps 200000)
    ;;
reduced | smoke)
    # Frictionless (twice as fast), and forces large enough that the drift is
    # resolved in stretches of 8 blocks, so that the short run still measures
    # the 1/sqrt(t) law rather than the skew of a ratio of noisy numbers.
    sets=(--set friction.mu=0)
    forces="0.5 1" t_force=0.5
    duration=2000 blocks=128
    s_duration=60 s_blocks=16 cost_frames=20000
    bench_opts=(--phases 64 --gas-time 50 --gas-seeds 2 --timing-steps 50000)
    # smoke: runs of 250 in 32 blocks (report 1) and of 20 in 8 blocks
    # (report 2), 2000 cost frames and 5 time units of equilibration: a
    # seventh of the steps and a fifth of the estimates (each an einstein
    # and an extrap). Report 3 is reduced's: cheap, and deterministic.
    [[ $mode == reduced ]] || duration=250 blocks=32 s_duration=20 s_blocks=8 cost_frames=2000 equilibrate=5
    ;;
*) die "MODE must be full, reduced or smoke, found '$mode'" ;;
esac
k_fit=8        # smallest stretch (blocks) in the fit: a jackknife of K blocks has K - 1 degrees of freedom
ses="1 2 5 10 20"
read -r -a force_list <<< "$forces"
nforces=${#force_list[@]}
t_index=-1
for k in "${!force_list[@]}"; do [[ ${force_list[k]} == "$t_force" ]] && t_index=$k; done
((t_index >= 0)) || die "t_force $t_force is not one of the forces $forces"

# every run starts afresh: no counts of an earlier campaign in another mode may join the globs below
w=$out/convergence
rm -rf "$w"
mkdir -p "$w/logs" "$w/time" "$w/samp" "$out/fig"
dt=$("$bin/dem" --describe "${sets[@]}" "$scene" | awk '$1 == "scene.derived.dt" { print $2 }')
[[ -n $dt ]] || die "no scene.derived.dt from dem --describe $scene"
dem_opts=(--no-progress "${sets[@]}" --equilibrate "$equilibrate")

# ---------------------------------------------------------------- jobs
# At most jobs_max background jobs; each writes NAME.tmp and renames it, so a
# failed job leaves no output and is caught by `need`.
throttle() { while (($(jobs -rp | wc -l) >= jobs_max)); do wait -n || true; done; }
# pipe OUTFILE LOG COMMAND...: COMMAND | cellify "${cellify_opts[@]}" > OUTFILE
pipe() {
    local target=$1 log=$2
    shift 2
    throttle
    (set -o pipefail; "$@" 2> "$log" | "$bin/cellify" "${cellify_opts[@]}" > "$target.tmp" 2>> "$log" &&
        mv "$target.tmp" "$target") &
}
need() {
    local f
    for f in "$@"; do
        [[ -s $f ]] || { echo "convergence: error: $f was not made; the logs of $w/logs:" >&2
                         tail -n 3 "$w"/logs/*.log >&2; exit 1; }
    done
}
# dem's or probe's summary: seconds of one core per simulated time unit
seconds_per_time() {
    awk -v dt="$dt" '/^(dem|probe): .* steps\/s/ { for (k = 1; k <= NF; k++) if ($k == "steps/s,") r = $(k - 1) }
                     END { if (r > 0) printf "%.6g\n", 1 / (r * dt); else print "nan" }' "$1"
}

# The sampling study's runs: the same number of steps for every interval, a
# whole number of blocks of block_steps steps (a multiple of every
# interval), so that block b covers the same stretch of the same trajectory
# at every interval.
s_block_steps=$(awk -v d="$s_duration" -v n="$s_blocks" -v dt="$dt" 'BEGIN { b = int(d / n / dt / 20 + 0.5) * 20; print (b < 20 ? 20 : b) }')
s_time=$(awk -v b="$s_block_steps" -v n="$s_blocks" -v dt="$dt" 'BEGIN { printf "%.17g\n", b * n * dt }')
# the cost streams: cost_frames frames at every interval (so that cellify's
# start-up weighs the same in each)
cost_time() { awk -v n="$cost_frames" -v se="$1" -v dt="$dt" 'BEGIN { printf "%.17g\n", n * se * dt }'; }

echo "convergence ($mode): dt $dt; report 1: $((1 + nforces)) runs of $duration; report 2: $((5 * (1 + nforces))) runs of $s_time; report 3: bench-discretisation" >&2

# ---------------------------------------------------------------- phase 1: baselines, bench, costs
cellify_opts=(--blocks "$blocks")
pipe "$w/time/base.counts" "$w/logs/time-base.log" "$bin/dem" "${dem_opts[@]}" --seed 101 --duration "$duration" "$scene"
throttle
("$bin/bench-discretisation" --scene "$scene" "${bench_opts[@]}" > "$w/dt.tsv.tmp" 2> "$w/logs/bench.log" &&
    mv "$w/dt.tsv.tmp" "$w/dt.tsv") &
for se in $ses; do
    mkdir -p "$w/samp/se$se"
    cellify_opts=(--block-frames $((s_block_steps / se)))
    pipe "$w/samp/se$se/base.counts" "$w/logs/samp-se$se-base.log" \
        "$bin/dem" "${dem_opts[@]}" --seed 201 --sample-every "$se" --duration "$s_time" "$scene"
done
# cellify's own cost per interval: a stored stream, counted alone (and dem's
# cost of writing it, after one time unit to let the bed land)
for se in $ses; do
    throttle
    ("$bin/dem" --no-progress "${sets[@]}" --equilibrate 1 --seed 301 --sample-every "$se" --duration "$(cost_time "$se")" "$scene" \
         > "$w/samp/cost-$se.traj" 2> "$w/logs/cost-se$se.log" &&
     "$bin/cellify" "$w/samp/cost-$se.traj" 2>> "$w/logs/cost-se$se.log" > /dev/null &&
     rm -f "$w/samp/cost-$se.traj" && mv "$w/logs/cost-se$se.log" "$w/logs/cost-se$se.done") &
done
wait
echo "convergence: baselines, bench and costs done at $SECONDS s" >&2
need "$w/time/base.counts" "$w/dt.tsv" "$w/samp"/se*/base.counts "$w"/logs/cost-se*.done
"$bin/einstein" "$w/time/base.counts" > "$w/time/flow.tsv" 2> "$w/logs/time-flow.log"

# ---------------------------------------------------------------- phase 2: probes
cellify_opts=(--blocks "$blocks")
probe_opts=(--flow "$w/time/flow.tsv" --skip-unresolved --cells "$cells")
for k in "${!force_list[@]}"; do
    pipe "$w/time/p$k.counts" "$w/logs/time-p$k.log" "$bin/probe" "${dem_opts[@]}" "${probe_opts[@]}" \
        --f-over-mg "${force_list[k]}" --seed $((102 + k)) --duration "$duration" "$scene"
done
for se in $ses; do
    cellify_opts=(--block-frames $((s_block_steps / se)))
    for k in "${!force_list[@]}"; do
        pipe "$w/samp/se$se/p$k.counts" "$w/logs/samp-se$se-p$k.log" "$bin/probe" "${dem_opts[@]}" "${probe_opts[@]}" \
            --f-over-mg "${force_list[k]}" --seed $((202 + k)) --sample-every "$se" --duration "$s_time" "$scene"
    done
done
wait
echo "convergence: probe runs done at $SECONDS s" >&2
need "$w"/time/p*.counts "$w"/samp/se*/p*.counts
grep -q '^# force_cell ' "$w/time/p0.counts" ||
    { echo "convergence: error: no probed cell has a flow direction in $w/time/flow.tsv" >&2; exit 1; }

# estimate DIR ROWS TAG...: einstein and extrap on DIR/base.counts and
# DIR/p*.counts (into DIR/est.temps, DIR/est.teff), then one line per cell
# and quantity appended to ROWS: TAG... quantity i j value err usable Pperp
# Jperp. T is the row at t_force, usable when einstein flags it ok; Teff is
# usable when it has an error and every force entered the fit. extrap does
# not judge the line (--min-p-value 0): here only the errors matter.
estimate() {
    local dir=$1 rows=$2 tag
    shift 2
    tag=$(IFS=$'\t'; echo "$*")
    "$bin/einstein" --base "$dir/base.counts" "$dir"/p*.counts > "$dir/est.temps" 2>> "$w/logs/analysis.log"
    "$bin/extrap" --min-p-value 0 "$dir/est.temps" > "$dir/est.teff" 2>> "$w/logs/analysis.log"
    awk -F'\t' -v OFS='\t' -v tag="$tag" -v tf="$t_force" -v nf="$nforces" '
        /^#/ || $1 == "i" { next }
        FILENAME ~ /temps$/ && $3 == tf { print tag, "T", $1, $2, $8, $9, ($10 == "ok"), $7, $5 }
        FILENAME ~ /teff$/ { print tag, "Teff", $1, $2, $3, $4, ($4 != "nan" && $8 == nf), "nan", "nan" }' \
        "$dir/est.temps" "$dir/est.teff" >> "$rows"
}
: > "$w/logs/analysis.log"

# ---------------------------------------------------------------- report 1: error against run time
# The runs' cost: one core's seconds per simulated time unit, per run.
s_base=$(seconds_per_time "$w/logs/time-base.log")
s_probes=()
for k in "${!force_list[@]}"; do s_probes+=("$(seconds_per_time "$w/logs/time-p$k.log")"); done
s_T=$(awk -v a="$s_base" -v b="${s_probes[t_index]}" 'BEGIN { print a + b }')
s_Teff=$(printf '%s\n' "$s_base" "${s_probes[@]}" | awk '{ s += $1 } END { print s }')
block_time=$(awk '$1 == "#" && $2 == "block_frames" { bf = $3 } $1 == "#" && $2 == "sample_dt" { sd = $3 }
                  END { printf "%.10g\n", bf * sd }' "$w/time/base.counts")

# The stretches: for K = 4, 8, ..., blocks, the run's blocks cut into
# blocks/K disjoint stretches of K blocks (renumbered from 0), each a
# complete measurement of length K * block_time: its error is the jackknife
# over its K blocks. The median of the stretches' errors is the typical
# error of a run that long (the median, not the rms: T = D/mu is a ratio,
# and the few short stretches whose drift came out small have a large T and
# a larger error, which would weight a mean); the stretches of one K
# together use all the data.
split_counts() {  # FILE K DIR: DIR/sS/NAME (NAME the file's name) for every stretch S
    awk -F'\t' -v OFS='\t' -v K="$2" -v out="$3" -v name="$(basename "$1")" '
        /^#/ { h = h (($0 ~ /^# blocks /) ? "# blocks " K : $0) "\n"; next }
        $1 == "block" { h = h $0 "\n"; next }
        { f = out "/s" int($1 / K) "/" name
          if (f != cur) { if (cur != "") close(cur); printf "%s", h > f; cur = f }
          $1 = $1 % K; print > f }' "$1"
}
rows=$w/time/rows.tsv   # K stretch quantity i j value err usable Pperp Jperp
: > "$rows"
for ((K = 4; K <= blocks; K *= 2)); do
    mkdir -p $(for ((s = 0; s < blocks / K; s++)); do echo "$w/time/K$K/s$s"; done)
    for f in "$w"/time/base.counts "$w"/time/p*.counts; do split_counts "$f" "$K" "$w/time/K$K"; done
    for ((s = 0; s < blocks / K; s++)); do estimate "$w/time/K$K/s$s" "$rows" "$K" "$s"; done
    rm -rf "$w/time/K$K"
done

# The time table, the exponents (a common slope of ln err against ln t over
# the cells, each cell its own intercept; its error from the scatter of the
# cells' own slopes) and the planner, in one awk pass over the rows.
header() {  # KIND: the magic line and the campaign's settings
    printf '# vibrotemp-%s 1\n# mode %s\n# scene %s\n# set %s\n# cells %s\n# forces %s\n# t_force %s\n' \
        "$1" "$mode" "$scene" "${sets[*]:-none}" "$cells" "$forces" "$t_force"
}
groups=$(pipelines/plan.sh "$bin/dem" "$scene" 3 1 1 0.5 | awk '$1 == "GROUPS" { print NF - 2 }')
awk -F'\t' -v OFS='\t' -v blocks="$blocks" -v bt="$block_time" -v kfit="$k_fit" -v sT="$s_T" -v sTeff="$s_Teff" \
    -v sbase="$s_base" -v sprobes="$(printf '%s ' "${s_probes[@]}")" -v nf="$nforces" -v groups="$groups" \
    -v time_out="$w/time.tsv" -v exp_out="$w/exponents.tsv" -v plan_out="$w/planner.tsv" -v minpts=3 '
    function median(a, n,   i, j, t) {  # of a[1..n], sorted in place
        for (i = 2; i <= n; i++) for (j = i; j > 1 && a[j - 1] > a[j]; j--) { t = a[j]; a[j] = a[j - 1]; a[j - 1] = t }
        return n == 0 ? "nan" : (n % 2 ? a[(n + 1) / 2] : (a[n / 2] + a[n / 2 + 1]) / 2)
    }
    function g(x,   s) { if (x == "nan") return "nan"; s = sprintf("%.6g", x); return s ~ /nan|inf/ ? "nan" : s }
    {
        c = $3 SUBSEP $4 SUBSEP $5; key = c SUBSEP $1
        if (!(key in nseg)) { order[++nkeys] = key }
        if (!(c in cell)) { cell[c] = 1; corder[++ncells] = c }
        nseg[key]++
        if ($8 == 1) { nok[key]++; sv[key] += $6; sv2[key] += $6 * $6; el[key, nok[key]] = $7 }
    }
    END {
        # the full run: K = blocks, one stretch
        for (n = 1; n <= nkeys; n++) {
            split(order[n], k, SUBSEP)
            if (k[4] == blocks && nok[order[n]] == 1) full[k[1] SUBSEP k[2] SUBSEP k[3]] = sv[order[n]]
        }
        for (n = 1; n <= nkeys; n++) {
            key = order[n]; split(key, k, SUBSEP); c = k[1] SUBSEP k[2] SUBSEP k[3]
            t[key] = k[4] * bt
            for (m = 1; m <= nok[key]; m++) one[m] = el[key, m]
            err[key] = median(one, nok[key] + 0)
            fit[key] = (k[4] >= kfit && nok[key] == nseg[key] && err[key] != "nan" && err[key] > 0) ? 1 : 0
            if (fit[key]) { m = ++np[c]; px[c, m] = log(t[key]); py[c, m] = log(err[key]) }
        }
        print "quantity", "cell", "exponent", "exponent_err", "points", "expected" > exp_out
        for (q = 1; q <= 2; q++) {
            Q = q == 1 ? "T" : "Teff"
            sxy = sxx = ncell = sb = sbb = 0; npts = 0
            for (ci = 1; ci <= ncells; ci++) {
                c = corder[ci]; split(c, k, SUBSEP); if (k[1] != Q || np[c] < minpts) continue
                mx = my = 0
                for (m = 1; m <= np[c]; m++) { mx += px[c, m]; my += py[c, m] }
                mx /= np[c]; my /= np[c]; cx[c] = mx; cy[c] = my
                cxy = cxx = 0
                for (m = 1; m <= np[c]; m++) { cxy += (px[c, m] - mx) * (py[c, m] - my); cxx += (px[c, m] - mx) ^ 2 }
                sxy += cxy; sxx += cxx; npts += np[c]
                b = cxy / cxx; ncell++; sb += b; sbb += b * b
                print Q, k[2] "," k[3], g(b), "nan", np[c], -0.5 > exp_out
            }
            slope[Q] = sxx > 0 ? sxy / sxx : "nan"
            berr = ncell > 1 ? sqrt((sbb - sb * sb / ncell) / (ncell - 1) / ncell) : "nan"
            print Q, "all", g(slope[Q]), g(berr), npts, -0.5 > exp_out
        }
        print "quantity", "i", "j", "blocks", "stretches", "stretches_used", "t_run", "core_s", "value", "err", "rel_err", "fitted", "fit_err", "scatter" > time_out
        # by quantity and cell, then run length: the rows of a cell are one line in a plot
        for (ci = 1; ci <= ncells; ci++) for (n = 1; n <= nkeys; n++) {
            key = order[n]; split(key, k, SUBSEP); c = k[1] SUBSEP k[2] SUBSEP k[3]
            if (c != corder[ci]) continue
            val = nok[key] > 0 ? sv[key] / nok[key] : "nan"
            rel = (err[key] != "nan" && (c in full) && full[c] > 0) ? err[key] / full[c] : "nan"
            law = (np[c] >= minpts && slope[k[1]] != "nan") ? exp(cy[c] + slope[k[1]] * (log(t[key]) - cx[c])) : "nan"
            # the scatter of the stretches own values: what the jackknife error should match
            m = nok[key]; sc = m >= 4 ? (sv2[key] - sv[key] * sv[key] / m) / (m - 1) : "nan"
            sc = (sc != "nan" && sc > 0) ? sqrt(sc) : "nan"
            print k[1], k[2], k[3], k[4], nseg[key], nok[key] + 0, g(t[key]), g(t[key] * (k[1] == "T" ? sT : sTeff)), g(val), g(err[key]), g(rel), (fit[key] && np[c] >= minpts) ? 1 : 0, g(law), g(sc) > time_out
        }
        # Planner: the fitted law of each cell, err = exp(a_c) t^b with the
        # common b; relative to the full run Teff of the cell; the median cell.
        b = slope["Teff"]; nc = 0; nr = 0
        for (ci = 1; ci <= ncells; ci++) {
            c = corder[ci]; split(c, k, SUBSEP)
            if (k[1] != "Teff" || np[c] < minpts || !((c in full) && full[c] > 0)) continue
            A[++nc] = exp(cy[c] - b * cx[c]) / full[c]
        }
        for (n = 1; n <= nkeys; n++) {
            split(order[n], k, SUBSEP); c = k[1] SUBSEP k[2] SUBSEP k[3]
            if (k[1] == "Teff" && k[4] == blocks && nok[order[n]] == 1 && (c in full) && full[c] > 0) R[++nr] = err[order[n]] / full[c]
        }
        Am = median(A, nc); Rm = median(R, nr)
        nsp = split(sprobes, sp, " "); sum_p = 0; for (n = 1; n <= nsp; n++) sum_p += sp[n]
        print "target_rel_err", "t_run", "t_run_half_law", "core_s_group", "campaign_runs", "campaign_core_s", "campaign_wall_s_j2", "typical_rel_err_full", "exponent" > plan_out
        split("0.1 0.05 0.01", targets, " ")
        for (n = 1; n <= 3; n++) {
            p = targets[n]
            tr = (b != "nan" && b < 0 && Am != "nan") ? exp(log(p / Am) / b) : "nan"
            th = Rm != "nan" ? blocks * bt * (Rm / p) ^ 2 : "nan"
            cs = tr != "nan" ? tr * sTeff : "nan"
            cc = tr != "nan" ? tr * (sbase + groups * sum_p) : "nan"
            print p, g(tr), g(th), g(cs), 1 + groups * nf, g(cc), (cc == "nan" ? "nan" : g(cc / 2)), g(Rm), g(b) > plan_out
        }
    }' "$rows"
{ header convergence-time; printf '# block_time %s\n# fit_min_blocks %s\n# core_s_per_time base %s probes %s\n' \
      "$block_time" "$k_fit" "$s_base" "${s_probes[*]}"; cat "$w/time.tsv"; } > "$out/convergence-time.tsv"
{ header convergence-exponents; printf '# fit_min_blocks %s\n' "$k_fit"; cat "$w/exponents.tsv"; } > "$out/convergence-exponents.tsv"
{ header convergence-planner; printf '# probe_groups %s\n# run_length_measured %s\n' "$groups" "$duration"; cat "$w/planner.tsv"; } \
    > "$out/convergence-planner.tsv"
rm -f "$w/time.tsv" "$w/exponents.tsv" "$w/planner.tsv"

echo "convergence: report 1 done at $SECONDS s" >&2

# ---------------------------------------------------------------- report 2: sampling interval
# Estimates on all blocks, then with block b left out of every run of the
# interval (base and probes alike: the runs are independent, so leaving the
# same block out of all of them is a delete-one jackknife of the joint
# sample). Block b is the same stretch of the same trajectory at every
# interval, so the jackknife of X(se)/X(1) - 1 pairs them: the shift's error
# is free of the noise every interval shares.
loo_split() {  # FILE N DIR: DIR/b/NAME (NAME the file's name) for b = 0..N-1, the counts without block b
    awk -F'\t' -v OFS='\t' -v N="$2" -v out="$3" -v name="$(basename "$1")" '
        /^# blocks / { $0 = "# blocks " (N - 1) }
        /^#/ || $1 == "block" { for (b = 0; b < N; b++) print > (out "/" b "/" name); next }
        { B = $1; for (b = 0; b < N; b++) if (b != B) { $1 = (B > b) ? B - 1 : B; print > (out "/" b "/" name) } }' "$1"
}
loo=$w/samp/loo.tsv   # se b quantity i j value err usable Pperp Jperp (b = -1: all blocks)
: > "$loo"
for se in $ses; do
    d=$w/samp/se$se
    mkdir -p $(for ((b = 0; b < s_blocks; b++)); do echo "$d/loo/$b"; done)
    for f in "$d"/base.counts "$d"/p*.counts; do loo_split "$f" "$s_blocks" "$d/loo"; done
    estimate "$d" "$loo" "$se" -1
    for ((b = 0; b < s_blocks; b++)); do estimate "$d/loo/$b" "$loo" "$se" "$b"; done
    rm -rf "$d/loo"
done
costs=$w/samp/costs.tsv
for se in $ses; do
    awk -v se="$se" -v t="$(cost_time "$se")" -v dt="$dt" '
        /^cellify: / { for (k = 1; k <= NF; k++) if ($k == "s" && $(k + 1) ~ /^\(/) c = $(k - 1) }
        /^dem: .* steps\/s/ { for (k = 1; k <= NF; k++) if ($k == "steps/s,") r = $(k - 1) }
        END { printf "%s\t%.6g\t%s\n", se, c / t, (r > 0 ? 1 / (r * dt) : "nan") }' \
        "$w/logs/cost-se$se.done"
done > "$costs"
# the fraction of the moves (cell changes) of each interval's baseline that
# jumped over a cell and were skipped (cellify warns above 1e-4)
for se in $ses; do
    awk -F'\t' -v se="$se" '!/^#/ && $1 != "block" { mv += $5 + $6 + $7 + $8 - $9 + $10; sk += $10 }
        END { printf "%s\t%.6g\n", se, (mv > 0 ? sk / mv : 0) }' \
        "$w/samp/se$se/base.counts"
done > "$w/samp/skipped.tsv"
{
    header convergence-sampling
    printf '# duration %s\n# blocks %s\n# block_steps %s\n# reference_sample_every 1\n# cost_frames %s\n' \
        "$s_time" "$s_blocks" "$s_block_steps" "$cost_frames"
    awk -F'\t' -v OFS='\t' -v dt="$dt" -v nb="$s_blocks" -v costs="$costs" -v skipped="$w/samp/skipped.tsv" '
        function g(x,   s) { if (x == "nan") return "nan"; s = sprintf("%.6g", x); return s ~ /nan|inf/ ? "nan" : s }
        BEGIN {
            while ((getline line < costs) > 0) { split(line, c, "\t"); ccost[c[1]] = c[2]; dcost[c[1]] = c[3] }
            while ((getline line < skipped) > 0) { split(line, c, "\t"); skip[c[1]] = c[2] }
        }
        { key = $1 SUBSEP $3 SUBSEP $4 SUBSEP $5; v[key, $2] = ($8 == 1) ? $6 : "nan"
          if ($2 == -1) { e[key] = $7; P[key] = $9; J[key] = $10
              if (!($1 in seen_se)) { seen_se[$1] = 1; sel[++nse] = $1 }
              q = $3 SUBSEP $4 SUBSEP $5; if (!(q in seen_c)) { seen_c[q] = 1; cl[++nc] = q } } }
        END {
            # by quantity and cell, then interval: the rows of a cell are one line in a plot
            for (a = 1; a <= nc; a++) for (m = 1; m <= nse; m++) order[++n] = sel[m] SUBSEP cl[a]
            print "sample_every", "sample_dt", "quantity", "i", "j", "value", "err", "shift", "shift_err", "Pperp_rate", "Jperp_rate", "skipped_moves", "cellify_s_per_time", "dem_s_per_time"
            for (m = 1; m <= n; m++) {
                split(order[m], k, SUBSEP); ref = 1 SUBSEP k[2] SUBSEP k[3] SUBSEP k[4]
                x = v[order[m], -1]; x1 = v[ref, -1]
                shift = (x != "nan" && x1 != "nan" && x1 != 0) ? x / x1 - 1 : "nan"
                # the paired jackknife of the shift over the blocks
                ok = shift != "nan"; s = ss = 0
                for (b = 0; b < nb && ok; b++) {
                    xb = v[order[m], b]; x1b = v[ref, b]
                    if (xb == "nan" || x1b == "nan" || x1b == 0) { ok = 0; break }
                    d[b] = xb / x1b - 1; s += d[b]
                }
                if (ok) { s /= nb; for (b = 0; b < nb; b++) ss += (d[b] - s) ^ 2; serr = sqrt((nb - 1) / nb * ss) } else serr = "nan"
                sdt = k[1] * dt
                Pr = (P[order[m]] == "nan" || P[order[m]] == "") ? "nan" : P[order[m]] / sdt
                Jr = (J[order[m]] == "nan" || J[order[m]] == "") ? "nan" : J[order[m]] / sdt
                print k[1], g(sdt), k[2], k[3], k[4], g(x), g(e[order[m]]), g(shift), g(serr), g(Pr), g(Jr), g(skip[k[1]]), g(ccost[k[1]]), g(dcost[k[1]])
            }
        }' "$loo"
} > "$out/convergence-sampling.tsv"

echo "convergence: report 2 done at $SECONDS s" >&2

# ---------------------------------------------------------------- report 3: discretisation
mv "$w/dt.tsv" "$out/convergence-dt.tsv"

# ---------------------------------------------------------------- figures
plot() {
    local png=$out/fig/$1.png
    gnuplot -e "$2; out='$png.tmp'" "pipelines/plots/$1.gp" \
        2> >(grep -v -e 'warning: No valid data points found' -e 'warning: All points out of range' -e '^$' >&2 || true) ||
        { rm -f "$png.tmp"; echo "convergence: error: pipelines/plots/$1.gp failed" >&2; exit 1; }
    mv "$png.tmp" "$png"
}
plot convergence-time "in='$out/convergence-time.tsv'; exps='$out/convergence-exponents.tsv'"
plot convergence-sampling "in='$out/convergence-sampling.tsv'"
plot convergence-dt "in='$out/convergence-dt.tsv'"

# ---------------------------------------------------------------- the report
# Helpers for the report's awk: rows of a table by column name (tables of
# this script: '#' header lines, one column line), numbers to 2 significant
# digits of their error, '—' for nan.
read -r -d '' AWKLIB <<'AWK' || true
/^#/ { next }
!named[FILENAME]++ { for (k = 1; k <= NF; k++) col[FILENAME, $k] = k; next }
function v(name) { return $(col[FILENAME, name]) }
function isnan(x) { return x == "nan" || x == "" }
function num(x, d) { return isnan(x) ? "—" : sprintf("%." (d == "" ? 3 : d) "g", x) }
# two significant digits without an exponent (run lengths)
function sig2(x,   p) { if (isnan(x)) return "—"; if (x < 100) return sprintf("%.2g", x); p = 10 ^ int(log(x) / log(10) - 1); return sprintf("%.0f", int(x / p + 0.5) * p) }
function floor_(x) { return (x < 0 && x != int(x)) ? int(x) - 1 : int(x) }
function decimals(e,   d) { d = 1 - floor_(log(e) / log(10)); return d < 0 ? 0 : (d > 12 ? 12 : d) }
function pm(x, e,   d) {
    if (isnan(x)) return "—"
    if (isnan(e) || e <= 0) return num(x)
    d = decimals(e)
    return sprintf("%." d "f ± %." d "f", x, e)
}
function pct(x, e) { return isnan(x) ? "—" : (isnan(e) ? sprintf("%.3g %%", 100 * x) : pm(100 * x, 100 * e) " %") }
function abs(x) { return x < 0 ? -x : x }
AWK

report() {
    local time=$out/convergence-time.tsv exps=$out/convergence-exponents.tsv plan=$out/convergence-planner.tsv
    local samp=$out/convergence-sampling.tsv dtt=$out/convergence-dt.tsv
    echo "# Convergence: run length, sampling interval, time step"
    echo
    echo "Mode \`$mode\`: scene \`$scene\`${sets[*]:+ with \`${sets[*]}\`}; cells $cells (one probe group of"
    echo "the campaign: bottom, middle and top of the region); T at f/mg = $t_force, Teff from f/mg = $forces."
    echo "Tables: \`convergence-time.tsv\`, \`convergence-exponents.tsv\`, \`convergence-planner.tsv\`,"
    echo "\`convergence-sampling.tsv\`, \`convergence-dt.tsv\`; figures in \`fig/\`. What every column means:"
    echo "docs/convergence.md."
    echo
    echo "## 1. Statistical error against run time"
    echo
    echo "One baseline and one probe run per force, $duration time units each (after $equilibrate of"
    echo "equilibration), cut into $blocks blocks of $block_time. A run of length t = K blocks is measured"
    echo "$blocks/K times over: the disjoint stretches of K blocks are separate runs, each with its own"
    echo "jackknife error over its K blocks; the error shown is their median (T = D/μ is a ratio: the"
    echo "few short stretches whose drift came out small have a large T and a larger error, which would"
    echo "weight a mean). Stretches of fewer than $k_fit blocks are listed but not fitted: a jackknife over"
    echo "K blocks has K − 1 degrees of freedom, and the ratio of a short stretch is skewed."
    echo "Core-seconds are one core's wall-clock seconds of the runs an estimate needs (T: the"
    echo "baseline and its probe run; Teff: the baseline and every probe run), measured from the runs'"
    echo "own summaries on this machine with $jobs_max jobs side by side."
    echo
    echo "![error against run time](fig/convergence-time.png)"
    echo
    awk -F'\t' -v blocks="$blocks" "$AWKLIB"'
        FILENAME == ARGV[1] && v("blocks") == blocks {
            c = v("i") "," v("j"); if (!(c in seen)) { seen[c] = 1; cells[++n] = c }
            val[v("quantity"), c] = v("value"); err[v("quantity"), c] = v("err"); rel[v("quantity"), c] = v("rel_err") }
        FILENAME == ARGV[2] && v("cell") != "all" { ex[v("quantity"), v("cell")] = v("exponent") }
        END {
            print "| cell | T | relative error | exponent | Teff | relative error | exponent |"
            print "| --- | --- | --- | --- | --- | --- | --- |"
            for (m = 1; m <= n; m++) { c = cells[m]
                printf "| %s | %s | %s | %s | %s | %s | %s |\n", c, pm(val["T", c], err["T", c]), pct(rel["T", c]), num(ex["T", c], 2),
                       pm(val["Teff", c], err["Teff", c]), pct(rel["Teff", c]), num(ex["Teff", c], 2) }
        }' "$time" "$exps"
    echo
    echo "(values of the whole runs; the exponent is each cell's own fitted slope of ln error against ln t.)"
    echo
    awk -F'\t' "$AWKLIB"'
        v("cell") == "all" { b[v("quantity")] = v("exponent"); e[v("quantity")] = v("exponent_err"); np[v("quantity")] = v("points") }
        END {
            print "| quantity | fitted exponent (all cells, one slope) | expected | points |"
            print "| --- | --- | --- | --- |"
            printf "| T | %s | −0.5 | %s |\n| Teff | %s | −0.5 | %s |\n", pm(b["T"], e["T"]), np["T"], pm(b["Teff"], e["Teff"]), np["Teff"]
            for (q = 1; q <= 2; q++) { Q = q == 1 ? "T" : "Teff"
                verdict[Q] = isnan(b[Q]) ? "could not be fitted" : \
                    ((isnan(e[Q]) ? abs(b[Q] + 0.5) < 0.15 : abs(b[Q] + 0.5) <= 2 * e[Q] + 0.05) ? "as 1/sqrt(t)" : "NOT as 1/sqrt(t)") }
            printf "\nThe error of T falls %s (exponent %s), that of Teff %s (exponent %s); the exponent'"'"'s\n", verdict["T"], pm(b["T"], e["T"]), verdict["Teff"], pm(b["Teff"], e["Teff"])
            print "error is the scatter of the cells'"'"' own slopes. The column `scatter` of the time table, the"
            print "spread of the stretches'"'"' own values, checks the jackknife errors where there are 4 or more stretches."
        }' "$exps"
    echo
    echo "**Planner** (Teff; a typical cell is the median over the cells of the fitted relative error;"
    echo "the fitted law is extrapolated; the −1/2 column scales the measured full-length error instead):"
    echo
    local groups_
    groups_=$(awk '$1 == "#" && $2 == "probe_groups" { print $3 }' "$plan")
    awk -F'\t' -v nf="$nforces" -v groups="$groups_" "$AWKLIB"'
        { n++; p[n] = v("target_rel_err"); t[n] = v("t_run"); th[n] = v("t_run_half_law"); cg[n] = v("core_s_group")
          runs = v("campaign_runs"); cc[n] = v("campaign_core_s"); cw[n] = v("campaign_wall_s_j2"); R = v("typical_rel_err_full"); b = v("exponent") }
        function hours(s) { return isnan(s) ? "—" : (s < 120 ? sprintf("%.0f s", s) : (s < 7200 ? sprintf("%.0f min", s / 60) : (s < 86400 * 3 ? sprintf("%.1f h", s / 3600) : sprintf("%.0f days", s / 86400)))) }
        END {
            print "| relative error of Teff | simulated time per run | (−1/2 law) | core time, 1 baseline + " nf " probe runs | whole region: " runs " runs, core time | wall time with -j2 |"
            print "| --- | --- | --- | --- | --- | --- |"
            for (m = 1; m <= n; m++)
                printf "| %g %% | %s | %s | %s | %s | %s |\n", 100 * p[m], sig2(t[m]), sig2(th[m]), hours(cg[m]), hours(cc[m]), hours(cw[m])
            printf "\n**What to conclude:** a typical cell has a relative Teff error of %s after the measured\n", pct(R)
            printf "runs; the error falls as t^(%s). For 10 %% run each run for %s time units, for 5 %% for\n", num(b, 2), sig2(t[1])
            printf "%s, for 1 %% for %s (the whole region: %d probe groups x %d forces + a baseline; the\n", sig2(t[2]), sig2(t[3]), groups, nf
            printf "baseline may need to be longer for the correction, whose denominator depends on the flow).\n"
        }' "$plan"
    echo
    echo "## 2. Sampling interval"
    echo
    echo "The same baseline and probe runs (same seeds, the same $s_time time units) sampled every 1, 2, 5,"
    echo "10 and 20 steps: every interval sees the same trajectory, so the shift of an estimate from"
    echo "sample_every = 1 has a paired jackknife error ($s_blocks blocks, each the same stretch of the"
    echo "trajectory at every interval) far below the estimate's own. The escape probability P⊥ and the"
    echo "drift J⊥ are both per snapshot; shown per unit time they must not depend on the interval while it"
    echo "is short against the time a particle takes to cross a cell, and their ratio T must not at all."
    echo
    echo "![sampling interval](fig/convergence-sampling.png)"
    echo
    awk -F'\t' "$AWKLIB"'
        { se = v("sample_every"); if (!(se in seen)) { seen[se] = 1; ses[++n] = se }
          sk[se] = v("skipped_moves"); cc[se] = v("cellify_s_per_time"); dc[se] = v("dem_s_per_time"); sdt[se] = v("sample_dt")
          q = v("quantity"); c = v("i") "," v("j")
          if (!isnan(v("shift")) && !isnan(v("shift_err"))) { ns[se, q]++; ss[se, q] += v("shift"); se2[se, q] += v("shift_err") ^ 2
              if (abs(v("shift")) > worst[se, q]) worst[se, q] = abs(v("shift")) }
          # P and J per unit time summed over the cells (so that a cell with a tiny drift does not dominate)
          if (q == "T" && !isnan(v("Pperp_rate")) && !isnan(v("Jperp_rate"))) { P[se] += v("Pperp_rate"); J[se] += v("Jperp_rate") }
          if (q == "Teff" && !isnan(v("err")) && v("value") > 0) rr[se, ++nr[se]] = v("err") / v("value")
        }
        function mean(se, q) { return ns[se, q] > 0 ? ss[se, q] / ns[se, q] : "nan" }
        function merr(se, q) { return ns[se, q] > 0 ? sqrt(se2[se, q]) / ns[se, q] : "nan" }
        function rshift(A, se) { return (A[1] != 0 && (se in A)) ? A[se] / A[1] - 1 : "nan" }
        function median(se,   i, j, t, m) { m = nr[se]
            for (i = 2; i <= m; i++) for (j = i; j > 1 && rr[se, j - 1] > rr[se, j]; j--) { t = rr[se, j]; rr[se, j] = rr[se, j - 1]; rr[se, j - 1] = t }
            return m == 0 ? "nan" : (m % 2 ? rr[se, (m + 1) / 2] : (rr[se, m / 2] + rr[se, m / 2 + 1]) / 2) }
        END {
            print "| sample_every | sample_dt | T shift (mean of cells) | Teff shift | P⊥ per time, shift | J⊥ per time, shift | skipped moves | cellify core-s per time unit | dem core-s per time unit |"
            print "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"
            for (m = 1; m <= n; m++) { se = ses[m]
                printf "| %s | %s | %s | %s | %s | %s | %s | %s | %s |\n", se, num(sdt[se]), pct(mean(se, "T"), merr(se, "T")), pct(mean(se, "Teff"), merr(se, "Teff")),
                       pct(rshift(P, se)), pct(rshift(J, se)), num(sk[se], 2), num(cc[se], 2), num(dc[se], 2) }
            print "\n(shifts from sample_every = 1; T and Teff: the mean over the cells with a paired error, whose"
            print "error is that of the mean; P⊥, J⊥: of their sums over the cells; skipped moves: the fraction of the"
            print "baseline'"'"'s cell changes that jumped over a cell.)"
            d = 10
            st = mean(d, "Teff"); sterr = merr(d, "Teff"); tt = mean(d, "T"); tterr = merr(d, "T")
            printf "\n**What to conclude:** at the default sample_every = 10, T differs from its value at every step by\n"
            printf "%s and Teff by %s (the largest single cell: %s). ", pct(tt, tterr), pct(st, sterr), pct(worst[d, "Teff"])
            if (isnan(st) || isnan(tt)) printf "The shift could not be measured in these runs.\n"
            else {
                if (abs(st) <= 2 * sterr && abs(tt) <= 2 * tterr) printf "Both are zero within two paired standard errors: the default is\nconverged to within %s for T and %s for Teff, ", pct(abs(tt) + 2 * tterr), pct(abs(st) + 2 * sterr)
                else printf "That is a resolved shift (beyond two paired standard errors): the default\ninterval is NOT converged at this precision, "
                printf "against a statistical error of Teff of %s in a typical cell of these\nruns. ", pct(median(d))
            }
            printf "Per unit time P⊥ changes by %s and J⊥ by %s from 1 to 10 steps, at 20 by %s and %s\n", pct(rshift(P, d)), pct(rshift(J, d)), pct(rshift(P, 20)), pct(rshift(J, 20))
            printf "(where %s of the cell changes jump over a cell)", num(sk[20], 2)
            if (!isnan(rshift(J, d)) && abs(rshift(J, d)) > 2 * abs(rshift(P, d))) printf ": it is the drift per unit time that depends on the\ninterval, not the escape rate (presumably because the response to the force builds up over the time a\ndisk spends in the forced cell, and a longer interval sees more of it).\n"
            else printf ".\n"
            # the longest interval whose T and Teff shifts are both zero within two paired errors
            ok = 1
            for (m = 2; m <= n; m++) { se = ses[m]
                if (isnan(mean(se, "T")) || isnan(mean(se, "Teff")) || abs(mean(se, "T")) > 2 * merr(se, "T") || abs(mean(se, "Teff")) > 2 * merr(se, "Teff")) break
                ok = m }
            se = ses[ok]
            if (ok > 1) printf "The longest interval whose shifts are zero within two paired errors is %s steps; cellify there costs\n%s of dem (%s at 10). ", se, pct(cc[se] / dc[se]), pct(cc[d] / dc[d])
            else printf "No interval longer than one step is consistent with it; cellify at 1 step costs %s of dem (%s at 10). ", pct(cc[1] / dc[1]), pct(cc[d] / dc[d])
            if (ok < 4) printf "Once the statistical error of Teff is below about %s (twice the default'"'"'s shift),\nsample every %s steps (--sample-every or run.sample_every), or quote the interval with the result.\n", pct(2 * abs(st)), se
        }' "$samp"
    echo
    echo "## 3. Discretisation error against cost"
    echo
    awk '$1 == "#" && $2 == "contact" { printf "- contact %s: e = %.5f, t_c = %.5f (analytic)\n", $3, $5, $7 }
         $1 == "#" && $2 == "phases" { printf "- %s impact phases per contact type\n", $3 }
         $1 == "#" && $2 == "gas" { $1 = $2 = ""; sub(/^ +/, ""); printf "- energy: gas of %s\n", $0 }
         $1 == "#" && $2 == "gas_time" { printf "- energy: over %s time units, the rms over the gases of the final relative error\n", $3 }' "$dtt"
    echo
    echo "e and t_c: the mean over evenly spread impact phases of a head-on collision (the bed samples the"
    echo "phases uniformly), for the contact type where the error is largest; the worst single phase"
    echo "beside it. Energy: the rms relative energy error at the end of an elastic (η = 0), frictionless,"
    echo "gravity-free gas in a fixed box over the same simulated time at every step. Cost: ns per step of"
    echo "the scene, and the core-seconds per simulated time unit that follow."
    echo
    echo "![discretisation error against cost](fig/convergence-dt.png)"
    echo
    awk -F'\t' "$AWKLIB"'
        { n++; s[n] = v("steps_per_contact"); de[n] = v("e_rel_err"); dtc[n] = v("tc_rel_err"); wp[n] = v("e_worst_phase_rel")
          en[n] = v("energy_rms"); ns[n] = v("ns_per_step"); c[n] = v("core_s_per_time"); dt[n] = v("dt"); if (s[n] == 50) d = n }
        function slope(A,   m, x, y, sx, sy, sxx, sxy, k) { k = sx = sy = sxx = sxy = 0
            for (m = 1; m <= n; m++) if (!isnan(A[m]) && A[m] != 0) { x = log(s[m]); y = log(abs(A[m])); k++; sx += x; sy += y; sxx += x * x; sxy += x * y }
            return k > 1 ? (k * sxy - sx * sy) / (k * sxx - sx * sx) : "nan" }
        END {
            print "| steps per contact | dt | e (phase mean) | t_c (phase mean) | e, worst phase | energy error | ns per step | core-s per time unit | cost against 50 |"
            print "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"
            for (m = 1; m <= n; m++)
                printf "| %s%s%s | %s | %s | %s | %s | %s | %.0f | %s | %s |\n", (m == d ? "**" : ""), s[m], (m == d ? "** (default)" : ""), num(dt[m]), pct(de[m]), pct(dtc[m]), pct(wp[m]),
                       num(en[m], 2), ns[m], num(c[m], 2), (d ? num(c[m] / c[d], 2) : "—")
            printf "\nFitted order (slope of ln|error| against ln steps per contact): e %s, t_c %s, energy %s\n", num(slope(de), 3), num(slope(dtc), 3), num(slope(en), 3)
            print "(expected −2: the scheme is second order, and the energy error of each collision is (ω0 dt)²)."
            if (d) {
                printf "\n**What to conclude:** at the default 50 steps per contact e is off by %s and t_c by %s\n", pct(de[d]), pct(dtc[d])
                printf "(phase means; a single collision by up to %s), and an elastic gas keeps its energy to %s over\n", pct(wp[d]), num(en[d], 2)
                printf "%s time units. The dissipation per collision, 1 − e², moves by 2e²/(1 − e²) times the relative error of e:\n", gas_time
                printf "%s at the default, against a statistical error of Teff of 1–10 %% in any affordable campaign.\n", pct(abs(de[d]) * amp)
                best = 0; for (m = n; m >= 1; m--) if (abs(de[m]) * amp <= 0.002) best = m
                if (!best) printf "No step of the table keeps the dissipation error below 0.2 %%: use the finest.\n"
                else {
                    printf "The coarsest step whose dissipation error stays below 0.2 %% (a fifth of the planner'"'"'s smallest\n"
                    printf "target, 1 %%) is %s steps per contact, at %s times the cost of the default. ", s[best], num(c[best] / c[d], 2)
                    printf "The coarsest of the table,\n%s, saves %s %% of the cost of 50 but is off by %s in e (single collisions by %s); ", s[1], sprintf("%.0f", 100 * (1 - c[1] / c[d])), pct(de[1]), pct(wp[1])
                    if (d < n) printf "100 costs\n%s times as much as 50 for an error of e of %s.", num(c[d + 1] / c[d], 2), pct(de[d + 1])
                    printf " Use %s.\n", best == d ? "the default 50" : s[best] " steps per contact"
                }
            }
        }' amp="$(awk '$1 == "#" && $2 == "contact" { e = $5; print 2 * e * e / (1 - e * e); exit }' "$dtt")" \
           gas_time="$(awk '$1 == "#" && $2 == "gas_time" { print $3 }' "$dtt")" "$dtt"
}
report > "$out/convergence.md.tmp"
mv "$out/convergence.md.tmp" "$out/convergence.md"
if grep -qiw -e inf -e '-inf' "$out"/convergence-*.tsv "$out/convergence.md"; then
    echo "convergence: error: an output holds inf" >&2; exit 1
fi
echo "convergence: $out/convergence.md, tables $out/convergence-*.tsv, figures $out/fig/convergence-*.png" >&2
