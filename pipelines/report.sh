#!/usr/bin/env bash
# The markdown report of one campaign (SPEC §7), from its tables and logs.
# Usage: pipelines/report.sh OUT SCENE.ini > OUT/report.md.tmp
# OUT holds flow.tsv, temps.tsv, teff.tsv, t0.tsv, logs/*.log and fig/*.png
# (the layout Makefile.pipeline writes); SCENE.ini is the campaign's scene,
# quoted for its description. Every number comes from the '# scene.*' and
# '# summary.*' lines and the rows of the tables, never from the scene file.
# Values that cannot be computed print as '—'; a value is printed to the
# second significant digit of its error.
set -euo pipefail
# numbers with a decimal point whatever the user's locale
unset LC_ALL
export LC_NUMERIC=C

die() { echo "report.sh: error: $*" >&2; exit 2; }
[[ $# -eq 2 ]] || die "usage: report.sh OUT SCENE.ini (found $# arguments)"
out=$1
scene=$2
[[ -d $out ]] || die "$out: not a directory, expected a campaign output directory"
[[ -r $scene ]] || die "$scene: cannot read the scene file"
for t in flow temps teff t0; do
    [[ -r $out/$t.tsv ]] || die "$out/$t.tsv: missing, expected the campaign's $t table"
    head -n 1 "$out/$t.tsv" | grep -qx "# vibrotemp-$t 1" ||
        die "$out/$t.tsv:1: expected '# vibrotemp-$t 1', found '$(head -c 60 "$out/$t.tsv" | head -n 1)'"
done

# Formatting helpers (FMT) and the reading of tables (TABLE) for awk.
read -r -d '' FMT <<'AWK' || true
function isnan(s) { return s ~ /^[-+]?[nN][aA][nN]$/ || s == "" }
function isnumber(s) { return s ~ /^[-+]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?$/ }
function floor_(x) { return (x < 0 && x != int(x)) ? int(x) - 1 : int(x) }
# decimals that show e to two significant digits (none above 99)
function decimals(e,   d) {
    d = 1 - floor_(log(e) / log(10))
    return d < 0 ? 0 : (d > 12 ? 12 : d)
}
# x alone: '—' for nan, as written when not a number (so an 'inf' shows)
function num(x) {
    if (isnan(x)) return "—"
    if (!isnumber(x)) return x
    return sprintf("%.4g", x)
}
# x ± e rounded to e's second significant digit
function pm(x, e,   d) {
    if (isnan(x)) return "—"
    if (!isnumber(x)) return x
    if (!isnumber(e)) return num(x) (isnan(e) ? "" : " ± " e)
    if (e <= 0) return num(x)
    d = decimals(e)
    return sprintf("%." d "f ± %." d "f", x, e)
}
function code(s) { return "`" s "`" }
AWK
# A table: '#'-lines are 'KEY VALUE' header lines (also the summary after
# the rows), the first other line names the columns; hdr[FILE_NUMBER, KEY]
# keeps the first line of each key, nhdr[FILE_NUMBER, KEY] counts its lines,
# col[FILE_NUMBER, NAME] is a column's number. Tables are tab-separated.
read -r -d '' TABLE <<'AWK' || true
FNR == 1 { file++; named = 0 }
/^#/ {
    split($0, w, " "); key = w[2]; nhdr[file, key]++
    if (!((file, key) in hdr)) hdr[file, key] = substr($0, length("# " key) + 2)
    next
}
!named { for (k = 1; k <= NF; k++) col[file, $k] = k; named = 1; next }
function v(name) { return $(col[file, name]) }
AWK
LIB="$FMT
$TABLE"

# word N of the first '# KEY ...' header line of a table ('' if absent)
hdr() { awk -v k="$2" -v n="${3:-1}" '$1 == "#" && $2 == k { print $(2 + n); exit }' "$1"; }
# a number to 4 significant digits, '—' when absent
g4() { if [[ -n $1 ]]; then printf '%.4g' "$1"; else printf '—'; fi; }

flow=$out/flow.tsv temps=$out/temps.tsv teff=$out/teff.tsv t0=$out/t0.tsv
read -r i_min i_max j_min j_max < <(awk '$2 == "scene.cells.region" { print $3, $4, $5, $6; exit }' "$flow")
[[ -n ${j_max:-} ]] || die "$flow: no '# scene.cells.region' header line, expected the region 'i_min i_max j_min j_max'"

section_title() {
    local name
    name=$(basename "$scene" .ini)
    echo "# Campaign report: $name"
    echo
    echo "Scene \`$scene\`, outputs in \`$out\`; the effective temperature T = D/μ"
    echo "of Kiyono & Taguchi measured cell by cell, extrapolated to f = 0 (Teff) and"
    echo "corrected for the convection of the neighbouring cells (T0)."
    echo "Units: particle diameter d = 1, particle mass m = 1, g = $(hdr "$flow" scene.gravity.g),"
    echo "time t as in the paper, temperatures in m d²/t²."
    echo
    # the scene file's own description: its leading comment block
    awk '/^#/ { sub(/^# ?/, "> "); print; next } { exit }' "$scene"
    echo
}

section_scene() {
    echo "## Scene"
    echo
    echo "From the \`# scene.*\` header lines of \`flow.tsv\` (the resolved scene of the baseline)."
    echo
    awk -F '\t' "$LIB"'
    END {
        ns = nhdr[1, "species"]
        g = hdr[1, "scene.gravity.g"]
        print "| quantity | value |"
        print "| --- | --- |"
        printf "| particles | %s (%d species) |\n", hdr[1, "particles"], ns
        printf "| vessel width W | %s d, walls %s, lid %s |\n", hdr[1, "scene.vessel.width"], hdr[1, "scene.vessel.side_walls"], hdr[1, "scene.vessel.lid"]
        printf "| wall and bottom factor on k, η | %s |\n", hdr[1, "scene.vessel.wall_factor"]
        printf "| drive y_b = A sin ωt | A = %s d, ω = %s /t |\n", hdr[1, "scene.drive.amplitude"], hdr[1, "scene.drive.omega"]
        printf "| Γ = Aω²/g (derived) | %.4g |\n", hdr[1, "scene.derived.Gamma"]
        printf "| gravity g | %s d/t² |\n", g
        mu = hdr[1, "scene.friction.mu"]
        printf "| friction μ | %s |\n", (mu == "" || mu == 0) ? "0 (frictionless)" : mu
        printf "| time step dt (derived) | %.4g t, set by the %s contact, t_c / %s |\n", hdr[1, "scene.derived.dt"], hdr[1, "scene.derived.dt_set_by"], hdr[1, "scene.run.steps_per_contact"]
        printf "| snapshot interval (derived) | %.4g t, every %s steps |\n", hdr[1, "scene.derived.sample_dt"], hdr[1, "scene.run.sample_every"]
        printf "| baseline | %s t emitted after %s t of equilibration, seed %s |\n", hdr[1, "scene.run.duration"], hdr[1, "scene.run.equilibrate"], hdr[1, "scene.run.seed"]
        printf "| cells | ℓ = %s d, %s × %s, %s frame |\n", hdr[1, "scene.cells.ell"], hdr[1, "scene.cells.nx"], hdr[1, "scene.cells.ny"], hdr[1, "scene.cells.frame"]
        split(hdr[1, "scene.cells.region"], r, " ")
        printf "| region | %d ≤ i ≤ %d, %d ≤ j ≤ %d |\n", r[1], r[2], r[3], r[4]
        print ""
    }' "$flow"
    # the contact laws: one line per species ([particles] is the species 'all')
    echo "| species | count | diameter | mass | k | η | e (derived if not given) | t_c (derived if not given) |"
    echo "| --- | --- | --- | --- | --- | --- | --- | --- |"
    awk '$1 == "#" && $2 == "species" { print $3 } !/^#/ { exit }' "$flow" | while read -r name; do
        local p
        if [[ $name == all ]] && grep -q '^# scene.particles.count ' "$flow"; then
            p=(particles contact)
        else
            p=(species.$name species.$name)
        fi
        printf '| %s | %s | %s | %s | %s | %s | %s | %s |\n' "$name" \
            "$(hdr "$flow" "scene.${p[0]}.count")" "$(hdr "$flow" "scene.${p[0]}.diameter")" \
            "$(hdr "$flow" "scene.${p[0]}.mass")" "$(hdr "$flow" "scene.${p[1]}.k")" \
            "$(hdr "$flow" "scene.${p[1]}.eta")" "$(g4 "$(hdr "$flow" "scene.${p[1]}.e")")" \
            "$(g4 "$(hdr "$flow" "scene.${p[1]}.tc")")"
    done
    echo
    echo "<details><summary>Every resolved scene value</summary>"
    echo
    echo "| key | value |"
    echo "| --- | --- |"
    awk '!/^#/ { exit } $2 ~ /^scene\./ { val = $0; sub(/^# [^ ]+ /, "", val); printf "| `%s` | %s |\n", substr($2, 7), val }' "$flow"
    echo
    echo "</details>"
    echo
}

section_runs() {
    echo "## Runs and wall time"
    echo
    local logs=("$out"/logs/*.log)
    if [[ ! -e ${logs[0]} ]]; then
        echo "No run logs in \`$out/logs/\`."
        echo
        return
    fi
    awk -v dts="$(hdr "$flow" sample_dt)" "$FMT"'
    FNR == 1 {
        name = FILENAME; sub(/.*\//, "", name); sub(/\.log$/, "", name)
        kind = name; sub(/-.*/, "", kind)
        if (!(kind in runs)) { nk++; order[nk] = kind; runs[kind] = 0 }
        logs[kind]++
    }
    # dem: 307285 steps (61455 equilibration), 24584 frames, 1.93 s wall, 1.6e+05 steps/s, ...
    /^(dem|probe): [0-9]+ steps / {
        runs[kind]++; steps[kind] += $2
        e = $4; sub(/^\(/, "", e); equil[kind] += e
        n = split($0, part, ", ")
        for (p = 2; p <= n; p++) {
            if (part[p] ~ / frames$/) { split(part[p], w, " "); frames[kind] += w[1] }
            if (part[p] ~ / s wall$/) { split(part[p], w, " "); wall[kind] += w[1] }
        }
    }
    # cellify: 24584 frames, 2458300 particle-frames, 32 blocks of 769 frame pairs, 1.92 s (...)
    /^cellify: [0-9]+ frames/ {
        n = split($0, part, ", ")
        for (p = 2; p <= n; p++)
            if (part[p] ~ /^[0-9.eE+-]+ s( |$)/) { split(part[p], w, " "); cwall[kind] += w[1] }
    }
    END {
        print "| kind | logs | runs | steps (of which equilibration) | frames | simulated time emitted (t) | simulation wall (s) | steps/s | cellify wall (s) |"
        print "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"
        for (k = 1; k <= nk; k++) {
            K = order[k]
            printf "| %s | %d | %d | %.0f (%.0f) | %.0f | %.4g | %.1f | %s | %.1f |\n", K, logs[K], runs[K], steps[K], equil[K],
                frames[K], frames[K] * dts, wall[K], (wall[K] > 0 ? sprintf("%.3g", steps[K] / wall[K]) : "—"), cwall[K]
            T_logs += logs[K]; T_runs += runs[K]; T_steps += steps[K]; T_equil += equil[K]
            T_frames += frames[K]; T_wall += wall[K]; T_cwall += cwall[K]
        }
        printf "| **total** | %d | %d | %.0f (%.0f) | %.0f | %.4g | %.1f | %s | %.1f |\n", T_logs, T_runs, T_steps, T_equil,
            T_frames, T_frames * dts, T_wall, (T_wall > 0 ? sprintf("%.3g", T_steps / T_wall) : "—"), T_cwall
        print ""
        printf "%d runs, %.3g steps, %.0f s of simulation wall time", T_runs, T_steps, T_wall
        printf " (%.2f h; cellify runs beside each simulation in its pipe).", T_wall / 3600
        print " Wall times are summed over the runs: runs done side by side (`make -j`) take less elapsed time."
        if (T_logs > T_runs)
            printf "%d log(s) have no simulation summary line (a run that failed or has not finished).\n", T_logs - T_runs
        print ""
    }' "${logs[@]}"
}

# The per-cell table: the t0 rows, with the fit of the teff table.
section_tables() {
    echo "## Teff and T0 per cell"
    echo
    echo "Teff: intercept of the weighted straight line T(f) = Teff + slope·f through the cell's"
    echo "T(f) (\`teff.tsv\`; slope per unit force, f = (f/mg)·mg); S = −Σ_k Ĵ_k·ê⊥ over the 8"
    echo "neighbours and T0 = Teff (1 + √2) / (1 + S) (\`t0.tsv\`). Errors: one standard error."
    echo "The flag is \`t0.tsv\`'s (the first reason that applies, see below); only \`ok\` cells"
    echo "enter the summary."
    echo
    awk -F '\t' "$LIB"'
    file == 1 { k = v("i") SUBSEP v("j"); slope[k] = pm(v("slope"), v("slope_err")); chi[k] = isnumber(v("chi2_dof")) ? sprintf("%.2g", v("chi2_dof")) : num(v("chi2_dof")); npt[k] = v("n"); tflag[k] = v("flag") }
    file == 2 {
        if (!header_done) {
            print "| cell (i,j) | Teff | slope | χ²/dof | n | teff flag | S | T0 | flag |"
            print "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"
            header_done = 1
        }
        k = v("i") SUBSEP v("j")
        printf "| (%s,%s) | %s | %s | %s | %s | %s | %s | %s | %s |\n", v("i"), v("j"),
            pm(v("Teff"), v("Teff_err")), slope[k], chi[k], npt[k], code(tflag[k]),
            pm(v("S"), v("S_err")), pm(v("T0"), v("T0_err")), code(v("flag"))
    }
    END { if (!header_done) print "The t0 table has no rows." ; print "" }' "$teff" "$t0"
    # the two maps, laid out as the region (top row first), as in the paper's fig. 4
    local q table
    for q in Teff T0; do
        table=$t0 && [[ $q == Teff ]] && table=$teff
        echo "Map of $q over the region (top row first; \`*\`: flagged in \`$(basename "$table")\`; —: no value):"
        echo
        awk -F '\t' -v q="$q" -v i0="$i_min" -v i1="$i_max" -v j0="$j_min" -v j1="$j_max" "$LIB"'
        { k = v("i") SUBSEP v("j"); val[k] = pm(v(q), v(q "_err")) (v("flag") == "ok" ? "" : " *") }
        END {
            printf "| j \\ i |"; for (i = i0; i <= i1; i++) printf " %d |", i; print ""
            printf "| --- |"; for (i = i0; i <= i1; i++) printf " --- |"; print ""
            for (j = j1; j >= j0; j--) {
                printf "| %d |", j
                for (i = i0; i <= i1; i++) printf " %s |", ((i, j) in val) ? val[i, j] : "—"
                print ""
            }
            print ""
        }' "$table"
    done
}

section_left_out() {
    echo "## Cells left out"
    echo
    awk -F '\t' -v i0="$i_min" -v i1="$i_max" -v j0="$j_min" -v j1="$j_max" "$LIB"'
    BEGIN {
        why["empty"] = "no disk visited the cell in the baseline"
        why["too_few_blocks"] = "too few blocks of the counts for a jackknife error"
        why["flow_unresolved"] = "the baseline flow J of the cell is zero or not resolved: no direction ê⊥ for the force"
        why["drift_unresolved"] = "the drift J⊥ under the force is not resolved"
        why["drift_negative"] = "the drift J⊥ under the force points against the force"
        why["too_few_forces"] = "fewer than 2 forces with a usable T(f): no line to extrapolate"
        why["nonpositive_teff"] = "the line extrapolates to Teff ≤ 0"
        why["large_error"] = "Teff_err > max_rel_error · Teff (the paper drops such cells \"due to the large error\")"
        why["poor_fit"] = "T(f) is not a straight line within its errors (χ² probability below the threshold)"
        why["neighbour_missing"] = "a neighbour is outside the grid or has no usable flow direction: S cannot be formed"
        why["unstable_denominator"] = "1 + S is within min_denom_sigmas standard errors S_err of 0: T0 would be unbounded within the errors"
        why["negative_denominator"] = "1 + S < 0: the heuristic correction fails for this cell"
    }
    # the thresholds the tables were made with
    !thresholds++ {
        sub(/max_rel_error/, hdr[1, "extrap.max_rel_error"], why["large_error"])
        sub(/min_denom_sigmas/, hdr[1, "correct.min_denom_sigmas"], why["unstable_denominator"])
    }
    {
        seen[v("i"), v("j")] = 1
        if (v("flag") == "ok") nok++
        else leave(v("flag"), "(" v("i") "," v("j") ")")
    }
    # cells grouped by flag, the flags in the order they first appear
    function leave(flag, cell) {
        if (!(flag in cells)) { nflag++; order[nflag] = flag; cells[flag] = cell }
        else cells[flag] = cells[flag] " " cell
        count[flag]++; nleft++
    }
    END {
        for (j = j0; j <= j1; j++) for (i = i0; i <= i1; i++)
            if (!((i, j) in seen)) leave("not measured", "(" i "," j ")")
        why["not measured"] = "the cell has no row in the tables: no probe run forced it, or its runs failed"
        ncell = (i1 - i0 + 1) * (j1 - j0 + 1)
        printf "%d of the %d cells of the region are used; %d are left out", nok, ncell, nleft
        if (nleft == 0) { print "."; print ""; exit }
        print " (flagged cells keep their values in the tables above where they can be computed):"
        print ""
        print "| flag | cells | (i,j) | why |"
        print "| --- | --- | --- | --- |"
        for (n = 1; n <= nflag; n++) {
            f = order[n]
            printf "| %s | %d | %s | %s |\n", (f == "not measured" ? f : code(f)), count[f], cells[f], (f in why) ? why[f] : "see docs/formats"
        }
        print ""
    }' "$t0"
}

section_summary() {
    echo "## Summary"
    echo
    awk -F '\t' "$LIB"'
    function s(k) { return hdr[1, "summary." k] }
    END {
        n = s("cells_used")
        print "Over the cells flagged `ok` (`t0.tsv` summary; means unweighted, errors s/√n; CV = s/|mean| with its"
        print "delete-one-cell jackknife error; χ²/dof about the weighted mean, ≈ 1 if the value is constant within its errors):"
        print ""
        print "| | mean | CV (s/mean) | χ²/dof |"
        print "| --- | --- | --- | --- |"
        printf "| Teff | %s | %s | %s |\n", pm(s("Teff_mean"), s("Teff_mean_err")), pm(s("Teff_cv"), s("Teff_cv_err")), num(s("Teff_chi2_dof"))
        printf "| T0 | %s | %s | %s |\n", pm(s("T0_mean"), s("T0_mean_err")), pm(s("T0_cv"), s("T0_cv_err")), num(s("T0_chi2_dof"))
        print ""
        printf "Cells used: %s; summary flag %s.\n\n", num(n), code(s("flag"))
        if (isnumber(s("T0_mean")))
            printf "**Mean T0 = %s m d²/t²** over %s cells.\n\n", pm(s("T0_mean"), s("T0_mean_err")), num(n)
        else
            printf "**Mean T0: not computable** (%s cells used).\n\n", num(n)
        a = s("Teff_cv"); ae = s("Teff_cv_err"); b = s("T0_cv"); be = s("T0_cv_err")
        if (!isnumber(a) || !isnumber(b)) {
            print "**Uniformity:** the coefficients of variation cannot be computed (" code(s("flag")) ", " num(n) " cells used): no statement on whether the correction makes T0 more uniform than Teff."
        } else if (!isnumber(ae) || !isnumber(be)) {
            printf "**Uniformity:** CV(Teff) = %s and CV(T0) = %s, but their errors cannot be computed (%s, %s cells used; 3 are needed): no statement on whether the correction makes T0 more uniform than Teff.\n", num(a), num(b), code(s("flag")), num(n)
        } else {
            d = a - b; de = sqrt(ae * ae + be * be); z = de > 0 ? d / de : 0
            printf "**Uniformity:** CV(Teff) − CV(T0) = %s (errors combined in quadrature; %.1f σ). ", pm(d, de), z
            if (z > 2)
                print "CV(T0) < CV(Teff) beyond the errors: the correction makes T0 more uniform over the region than Teff, as the paper claims."
            else if (z < -2)
                print "CV(T0) > CV(Teff) beyond the errors: the correction makes T0 less uniform than Teff, contrary to the paper."
            else
                print "The two coefficients of variation do not differ beyond the errors (2 σ): this campaign can neither confirm nor refute that the correction makes T0 more uniform than Teff."
        }
        print ""
    }' "$t0"
}

# Mean Jy of sets of columns over the rows of the region, errors in quadrature.
section_flow() {
    echo "## Flow direction"
    echo
    awk -F '\t' -v i0="$i_min" -v i1="$i_max" -v j0="$j_min" -v j1="$j_max" "$LIB"'
    isnumber(v("Jy")) && isnumber(v("Jy_err")) && v("j") >= j0 && v("j") <= j1 {
        jy[v("i")] += v("Jy"); var[v("i")] += v("Jy_err") ^ 2; cnt[v("i")]++
    }
    { if (v("i") > nx) nx = v("i") }
    # mean Jy over the listed columns: sets M, E, N
    function mean(cols,   n, c, k, s, q) {
        n = split(cols, c, " "); s = 0; q = 0; N = 0
        for (k = 1; k <= n; k++) { s += jy[c[k]]; q += var[c[k]]; N += cnt[c[k]] }
        M = N > 0 ? s / N : "nan"; E = N > 0 ? sqrt(q) / N : "nan"
    }
    function sense(m, e) {
        if (!isnumber(m)) return "no data"
        if (m > 2 * e) return "up"
        if (m < -2 * e) return "down"
        return "not resolved (within 2σ of 0)"
    }
    function row(label, cols) {
        mean(cols)
        printf "| %s | %s | %d | %s | %s |\n", label, cols, N, pm(M, E), sense(M, E)
    }
    END {
        centre = ((i0 + i1) % 2 == 0) ? (i0 + i1) / 2 : ((i0 + i1 - 1) / 2) " " ((i0 + i1 + 1) / 2)
        edges = i0 " " i1
        gcentre = ((1 + nx) % 2 == 0) ? (1 + nx) / 2 : (nx / 2) " " (nx / 2 + 1)
        printf "Mean vertical flow Jy (d per snapshot; `flow.tsv`, the baseline) over the rows %d ≤ j ≤ %d of the region, errors combined in quadrature; up or down when beyond 2σ.\n\n", j0, j1
        print "| columns | i | cells | mean Jy | direction |"
        print "| --- | --- | --- | --- | --- |"
        row("centre of the region", centre); mc = M; ec = E
        row("edges of the region", edges); me = M; ee = E
        row("centre of the grid", gcentre)
        row("wall columns of the grid", 1 " " nx)
        print ""
        if (!isnumber(mc) || !isnumber(me)) { print "The flow of the region cannot be characterised (no resolved cells)."; print ""; exit }
        d = mc - me; de = sqrt(ec * ec + ee * ee)
        z = de > 0 ? d / de : 0  # outside printf: mawk reads a > there as a redirection
        printf "Centre minus edges: %s (%.1f σ). ", pm(d, de), z
        up_c = mc > 2 * ec; down_c = mc < -2 * ec; up_e = me > 2 * ee; down_e = me < -2 * ee
        if (up_c && down_e)
            print "**The flow is up in the centre column of the region and down at its edges, as in the paper (fig. 2).**"
        else if (down_c && up_e)
            print "**The flow is down in the centre column of the region and up at its edges: the reverse of the paper (fig. 2).**"
        else if (d > 2 * de)
            printf "**The centre column rises relative to the edges (the sense of the paper'\''s rolls), but the flow is not up in the centre and down at the edges (centre: %s, edges: %s).**\n", sense(mc, ec), sense(me, ee)
        else if (d < -2 * de)
            printf "**The centre column sinks relative to the edges (the reverse of the paper'\''s rolls); centre: %s, edges: %s.**\n", sense(mc, ec), sense(me, ee)
        else
            printf "**No convection pattern is resolved in the region: centre and edges do not differ beyond 2σ (centre: %s, edges: %s).**\n", sense(mc, ec), sense(me, ee)
        print ""
        print "Jy = ℓ (P(+) − P(−)) counts the moves of the cell'\''s disks out through its top minus those out through its bottom, per disk and snapshot: not the net flux through one boundary. Where the density falls with height (the upper bed) it is negative in every column, at the bottom positive, so the difference between the centre and the edges measures the rolls."
        print ""
    }' "$flow"
}

section_figures() {
    echo "## Figures"
    echo
    local name caption
    while IFS='|' read -r name caption; do
        [[ $name == snapshot && ! -e $out/snapshot.traj ]] && continue
        echo "- [$caption](fig/$name.png)"
        echo
        echo "  ![$caption](fig/$name.png)"
        echo
    done <<'LIST'
flow|Flow field J of the baseline over the grid, the region drawn (paper fig. 2 / 7b)
tf|T(f) against f/mg with the straight lines to f = 0, one panel per row of the region (paper fig. 3 / 8)
teff|Map of Teff over the region, flagged cells marked (paper fig. 4 / 9)
t0|T0 against Teff with the mean T0 (paper fig. 6 / 10)
snapshot|Snapshot of the bed, the two species in two colours (paper fig. 7a)
LIST
}

section_title
section_summary
section_flow
section_scene
section_runs
section_tables
section_left_out
section_figures
