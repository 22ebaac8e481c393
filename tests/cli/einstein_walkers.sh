#!/usr/bin/env bash
# Issue 3, test 2: lattice walkers with known answers. gen-walkers hops
# independent walkers with p_x+- = P +- DX/2, p_y+- = P +- DY/2 (P = 0.1, and
# 0.2 in cell (2,2)), on a grid of side ELL in the vessel frame of a moving
# bottom; exactly, in every cell: J = ELL (DX, DY), Pxout = Pyout = 2P,
# e_perp = (-DY, DX)/|D|, Pperp = |e_perp . (2P, 2P)|.
# (a) 50 small independent replicas through cellify + einstein: the spread of
#     (estimate - exact) / error has a standard deviation in [0.8, 1.25] for
#     Jx, Jy, Pperp and the direction of e_perp (its one degree of freedom:
#     the angle theta = atan2(ey, ex), whose error is the first-order
#     propagation of the J errors, sigma_theta = |J x sigma_J| / |J|^2; ex and
#     ey separately are not linear enough at this precision: ey ~ 1 - theta^2/2).
# (b) einstein on all 50 counts files together (their blocks kept separate):
#     every cell's J, Pperp and e_perp within 3 sigma of the exact values, and
#     Pxout, Pyout within 3 binomial sigma sqrt(p (1 - p) / occupancy).
source "$2/tests/support/cli-test.sh" "$@"
NX=4 NY=3 ELL=0.5 HOP=0.1 DX=0.04 DY=0.01 REPLICAS=50
for r in $(seq 1 $REPLICAS); do
    "$BIN/gen-walkers" --nx $NX --ny $NY --ell $ELL --walkers 200 --frames 1500 --hop $HOP \
        --cell-hop "2 2 0.2" --drift-x $DX --drift-y $DY --amplitude 0.8 --omega 2 --seed $r |
        "$BIN/cellify" --blocks 20 > "$scratch/r$r.counts" 2> /dev/null
    "$BIN/einstein" "$scratch/r$r.counts" > "$scratch/r$r.flow"
done
"$BIN/einstein" "$scratch"/r*.counts > "$scratch/all.flow"
grep -q "^# base_blocks $((20 * REPLICAS))\$" "$scratch/all.flow" || fail "the replicas' blocks should add up"

# z-values of one flow table: "quantity z" lines; exact values from the model.
zvalues() {
    awk -F'\t' -v ell=$ELL -v dx=$DX -v dy=$DY -v hop=$HOP -v pi=3.14159265358979 '
    /^#/ {next}
    !n {for (k = 1; k <= NF; k++) c[$k] = k; n = 1; next}
    {
        if ($c["flag"] != "ok") {print "flag", $c["i"], $c["j"], $c["flag"]; next}
        P = ($c["i"] == 2 && $c["j"] == 2) ? 0.2 : hop
        d = sqrt(dx * dx + dy * dy); ex = -dy / d; ey = dx / d
        pp = ex * 2 * P + ey * 2 * P; if (pp < 0) pp = -pp
        Jx = $c["Jx"]; Jy = $c["Jy"]; sx = $c["Jx_err"]; sy = $c["Jy_err"]
        st = sqrt((Jx * sy) ^ 2 + (Jy * sx) ^ 2) / (Jx * Jx + Jy * Jy)
        dt = atan2($c["ey"], $c["ex"]) - atan2(ey, ex)
        dt -= 2 * pi * int((dt + (dt > 0 ? pi : -pi)) / (2 * pi))  # wrapped into (-pi, pi]
        N = $c["occupancy"]
        print "Jx", (Jx - ell * dx) / sx
        print "Jy", (Jy - ell * dy) / sy
        print "Pperp", ($c["Pperp"] - pp) / $c["Pperp_err"]
        print "theta", dt / st
        print "Pxout", ($c["Pxout"] - 2 * P) / sqrt(2 * P * (1 - 2 * P) / N)
        print "Pyout", ($c["Pyout"] - 2 * P) / sqrt(2 * P * (1 - 2 * P) / N)
    }' "$1"
}

for r in $(seq 1 $REPLICAS); do zvalues "$scratch/r$r.flow"; done > "$scratch/z"
! grep -q '^flag' "$scratch/z" || fail "flagged cells in a replica: $(grep '^flag' "$scratch/z" | head -3)"
awk '{n[$1]++; s[$1] += $2; ss[$1] += $2 * $2}
     END {bad = 0
          for (q in n) {m = s[q] / n[q]; sd = sqrt((ss[q] - n[q] * m * m) / (n[q] - 1))
                        printf "%s: %d values, mean %.3f, sd %.3f\n", q, n[q], m, sd
                        if (q != "Pxout" && q != "Pyout" && (sd < 0.8 || sd > 1.25)) bad = 1}
          exit bad}' "$scratch/z" > "$scratch/spread" || fail "spread of z outside [0.8, 1.25]: $(cat "$scratch/spread")"
cat "$scratch/spread"

zvalues "$scratch/all.flow" > "$scratch/zall"
! grep -q '^flag' "$scratch/zall" || fail "flagged cells in the combined flow"
[ "$(wc -l < "$scratch/zall")" = $((6 * NX * NY)) ] || fail "expected every cell in the combined flow"
awk '{z = $2 < 0 ? -$2 : $2; if (z > 3) {print "  " $1 " off by " $2 " sigma"; bad = 1}} END {exit bad}' "$scratch/zall" ||
    fail "combined estimates more than 3 sigma from the exact values"
echo "einstein walkers: ok"
