#!/usr/bin/env bash
# pipelines/checkpointed.sh under a storm of stop signals, with stand-ins for
# dem and cellify (BIN is not used): a stopped run exits 3 only once the
# counter has ended and written its checkpoint, whatever number of SIGTERMs
# came and whenever, and leaves no process and no FIFO behind. bash 5.2's
# wait, cut short by trapped signals, returns 143 at once or -1 (the status
# lost); the script that took its status from wait exited 255 under this
# storm in 7 of 30 trials, and campaign_resume twice saw it end before
# cellify had. Without signals its status is the pipeline's under pipefail.
# CHECKPOINTED (default SRC/pipelines/checkpointed.sh) tries another runner.
source "$2/tests/support/cli-test.sh" "$@"
run=${CHECKPOINTED:-$SRC/pipelines/checkpointed.sh}

# The producer streams lines until SIGTERM, then exits 3 (dem, stopped).
# Each stand-in says when it is ready for signals (its trap set).
cat >"$scratch/producer" <<'EOF'
#!/usr/bin/env bash
trap 'exit 3' TERM
: >"$(dirname "$0")/ready-producer"
while :; do echo line; sleep 0.01; done
EOF
# The counter, like cellify on a pipe, leaves the stop to its upstream: it
# counts to the stream's end, takes 0.3 s over its checkpoint (named after
# --checkpoint), writes it, prints its table and exits 3.
cat >"$scratch/counter" <<'EOF'
#!/usr/bin/env bash
trap '' TERM
: >"$(dirname "$0")/ready-counter"
while [[ $1 != --checkpoint ]]; do shift; done
lines=$(wc -l)
sleep 0.3
echo "$lines" >"$2"
echo "table of $lines lines"
exit 3
EOF
# exits CODE: a stand-in that reads its input and exits CODE.
exits() { printf '#!/usr/bin/env bash\ncat >/dev/null\necho table\nexit %s\n' "$1" >"$scratch/exits-$1"; }
exits 0; exits 4; exits 5
chmod +x "$scratch"/*

for trial in 1 2 3 4 5 6 7 8 9 10; do
    ck=$scratch/ck$trial
    rm -f "$scratch"/ready-*
    "$run" "$ck" "$scratch/log" 1 "$scratch/producer" -- "$scratch/counter" >"$scratch/out" &
    pid=$!
    for ((waited = 0; waited < 1000; waited++)); do
        [[ -e $scratch/ready-producer && -e $scratch/ready-counter ]] && break
        sleep 0.01
    done
    sleep 0.1  # some lines through the pipe
    for _ in $(seq 300); do kill -TERM "$pid" 2>/dev/null || break; sleep 0.002; done &
    status=0
    wait "$pid" || status=$?
    [[ -e $ck.cellify ]] || fail "trial $trial: checkpointed.sh ended (exit $status) before the counter had"
    [[ $status == 3 ]] || fail "trial $trial: stopped, exit $status, expected 3"
    wait  # for the signalling loop
    [[ $(cat "$scratch/out") == "table of $(cat "$ck.cellify") lines" ]] ||
        fail "trial $trial: the counter's table is not on standard output: $(cat "$scratch/out")"
    [[ ! -e $ck.fifo ]] || fail "trial $trial: the FIFO $ck.fifo was left"
    ! pgrep -f "$scratch/(producer|counter)" >/dev/null || fail "trial $trial: a stand-in is still running"
done

# pipeline PRODUCER COUNTER EXPECTED: the status without signals.
pipeline() {
    local status=0
    "$run" "$scratch/ck-$1-$2" "$scratch/log" 1 "$scratch/$1" -- "$scratch/$2" >"$scratch/out" || status=$?
    [[ $status == "$3" ]] || fail "$1 | $2: exit $status, expected $3"
    [[ $(cat "$scratch/out") == table ]] || fail "$1 | $2: the counter's table is not on standard output"
}
pipeline exits-0 exits-0 0
pipeline exits-5 exits-0 5
pipeline exits-5 exits-4 4
pipeline exits-0 exits-4 4
echo "10 storms of SIGTERM: exit 3 after the counter each time; statuses as with pipefail"
