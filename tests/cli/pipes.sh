#!/usr/bin/env bash
# Issue 8, pipes:
# 1. every tool writing to standard output, read by `head -c 1000`, ends
#    quietly when head leaves: by SIGPIPE or with status 0, no message, no
#    hang; also when the parent ignores SIGPIPE (as some CI runners do);
# 2. a broken upstream (dem killed, a stream cut short) makes the downstream
#    fail with exit 2 and a message naming the stream and what is missing,
#    and the whole pipeline fails under pipefail.
source "$2/tests/support/cli-test.sh" "$@"
scene=$SRC/pipelines/scenes/uniform.ini

# Inputs whose outputs are far larger than a pipe's buffer (64 KiB), so that
# the writer is still writing when head leaves: a 100 x 100 grid of 0.2.
"$BIN/dem" --no-progress --duration 2 --equilibrate 0 --velocities "$scene" >"$scratch/run.traj" 2>/dev/null
"$BIN/cellify" --blocks 4 --nx 100 --ny 100 --ell 0.11 "$scratch/run.traj" >"$scratch/fine.counts" 2>/dev/null
# A temps, teff and flow table of 20000 cells (200 x 100), all usable.
awk 'BEGIN {
    print "# vibrotemp-temps 1"; print "# mass 1"; print "# gravity 98"; print "# grid 200 100 1 vessel"
    print "i\tj\tf_over_mg\tf\tJperp\tJperp_err\tPperp\tT\tT_err\tflag"
    for (j = 1; j <= 100; j++) for (i = 1; i <= 200; i++) for (f = 1; f <= 2; f++)
        printf "%d\t%d\t%g\t%g\t0.1\t0.01\t0.2\t%g\t0.1\tok\n", i, j, f / 10, f * 9.8, 1 + f / 10 }' >"$scratch/big.temps"
"$BIN/extrap" "$scratch/big.temps" >"$scratch/big.teff" 2>/dev/null
awk 'BEGIN {
    print "# vibrotemp-flow 1"; print "# mass 1"; print "# gravity 98"; print "# grid 200 100 1 vessel"
    print "i\tj\toccupancy\tJx\tJx_err\tJy\tJy_err\tPxout\tPyout\tex\tey\tPperp\tPperp_err\tflag"
    for (j = 1; j <= 100; j++) for (i = 1; i <= 200; i++)
        printf "%d\t%d\t1000\t0.2\t0.002\t0\t0.002\t0.3\t0.2\t0\t1\t0.2\t0.01\tok\n", i, j }' >"$scratch/big.flow"
long=(--no-progress --duration 1000 --equilibrate 0 "$scene")
writers=(
    "dem|$BIN/dem ${long[*]}"
    "dem|$BIN/dem --format text ${long[*]}"
    "probe|$BIN/probe --direction 0,1 --cells 5,5 --f-over-mg 0.1 ${long[*]}"
    "cellify|$BIN/cellify --blocks 4 --nx 100 --ny 100 --ell 0.11 $scratch/run.traj"
    "einstein|$BIN/einstein $scratch/fine.counts"
    "extrap|$BIN/extrap $scratch/big.temps"
    "correct|$BIN/correct --flow $scratch/big.flow $scratch/big.teff"
    "bedstats|$BIN/bedstats --columns 100000 --blocks 2 $scratch/run.traj"
)
for sigpipe in default ignored; do
    for w in "${writers[@]}"; do
        tool=${w%%|*}
        read -ra cmd <<<"${w#*|}"
        status=$(
            [[ $sigpipe == default ]] || trap '' PIPE
            set +e
            timeout 60 "${cmd[@]}" 2>"$scratch/err" | head -c 1000 >"$scratch/head"
            echo "${PIPESTATUS[0]}"
        )
        what="$tool | head -c 1000 (SIGPIPE $sigpipe)"
        [[ $status -ne 124 ]] || fail "$what: $tool still running after 60 s"
        [[ $status -eq 0 || $status -eq 141 ]] || fail "$what: exit $status (expected 0 or SIGPIPE): $(cat "$scratch/err")"
        [[ $(stat -c %s "$scratch/head") -eq 1000 ]] || fail "$what: head got less than 1000 bytes"
        if awk -v p="^$tool: error" '$0 ~ p { found = 1 } END { exit !found }' "$scratch/err"; then
            fail "$what: a message on stderr: $(cat "$scratch/err")"
        fi
    done
done
echo "every writer ends quietly when its reader leaves (SIGPIPE default and ignored)"

# A dem killed mid-run: cellify names the stream and how far it got.
set +e
(
    "$BIN/dem" "${long[@]}" 2>/dev/null &
    echo $! >"$scratch/dem.pid"
    wait
) 2>/dev/null | "$BIN/cellify" >"$scratch/out" 2>"$scratch/err" &
reader=$!
for _ in $(seq 100); do [[ -s $scratch/dem.pid ]] && break; sleep 0.05; done
sleep 1
kill -KILL "$(cat "$scratch/dem.pid")"
wait $reader
status=$?
set -e
[[ $status -eq 2 ]] || fail "cellify after a killed dem: exit $status, expected 2: $(cat "$scratch/err")"
grep -qE '^cellify: error: <stdin>: truncated stream: (a partial frame|end of data) after [0-9]+ of [0-9]+ frames' \
    "$scratch/err" || fail "cellify after a killed dem: $(cat "$scratch/err")"
echo "dem killed: $(cat "$scratch/err")"

# A stream cut short, through the whole chain: cellify says why, einstein
# that its input is empty, and pipefail fails the pipeline. The cut is
# halfway through frame 21 (a frame is 16 + 4 * 100 * 2 bytes), after the
# header, whose length depends on the paths in its command line: a fixed
# byte count fell on a frame boundary for one clone's path.
short=("$BIN/dem" --no-progress --duration 5 --equilibrate 0 "$scene")
"${short[@]}" >"$scratch/short.traj" 2>/dev/null
header=$(grep -abo '^end_header$' "$scratch/short.traj" | head -1 | cut -d: -f1)
[[ -n $header ]] || fail "dem's stream has no end_header line"
cut=$((header + 11 + 20 * 816 + 408))
set +e
"${short[@]}" 2>/dev/null | head -c $cut |
    "$BIN/cellify" 2>"$scratch/cellify.err" | "$BIN/einstein" - >"$scratch/flow" 2>"$scratch/einstein.err"
status=$?
set -e
[[ $status -eq 2 ]] || fail "dem | head | cellify | einstein: pipefail status $status, expected 2"
grep -qE '^cellify: error: <stdin>: truncated stream: a partial frame after [0-9]+ of [0-9]+ frames' \
    "$scratch/cellify.err" || fail "cellify on a cut stream: $(cat "$scratch/cellify.err")"
grep -qx 'einstein: error: <stdin>: empty input, expected a counts table .*' "$scratch/einstein.err" ||
    fail "einstein after a failed cellify: $(cat "$scratch/einstein.err")"
[[ ! -s $scratch/flow ]] || fail "einstein wrote a flow table from nothing"
echo "stream cut short: $(cat "$scratch/cellify.err"); $(cat "$scratch/einstein.err")"
