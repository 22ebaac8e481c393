#!/usr/bin/env bash
# dem and probe stopped and resumed write the byte-identical stream (issue 8,
# docs/formats/checkpoint.md):
# 1. chains of --stop-after, each piece resumed from the checkpoint of the one
#    before: the pieces, concatenated, are the uninterrupted stream, for the
#    uniform scene frictionless and with friction, the two-species
#    segregated scene, the text format with velocities, and probe; each stop
#    exits 3 with its message;
# 2. a periodic checkpoint, as a SIGKILL leaves it behind: the first
#    stream_bytes bytes of the uninterrupted stream, then what the run
#    resumed from it writes, are that stream; the checkpoints fall on the
#    first frame at or after each multiple of --checkpoint-every;
# 3. SIGTERM while running, twice in a chain for dem, once for probe: exit 3
#    after a whole frame, and the resumed pieces are the uninterrupted stream.
source "$2/tests/support/checkpoint-test.sh" "$@"
short=(--no-progress --equilibrate 5 --duration 2)  # the state at the walls long changed since the start
probing=(--direction 0,1 --cells "4,5 8,5" --f-over-mg 0.5)

# chain NAME TOOL "STOPS" ARGS...: the run uninterrupted, then stopped at
# each of STOPS (stream times) and resumed, until the end.
chain() {
    local name=$1 tool=$2 stops=$3
    shift 3
    local d=$scratch/$name k=0 status t
    mkdir "$d"
    "$BIN/$tool" "$@" >"$d/full" 2>"$d/full.err" || fail "$name: the uninterrupted run exited $?: $(cat "$d/full.err")"
    local resume=()
    for t in $stops end; do
        k=$((k + 1))
        local stop=()
        [[ $t == end ]] || stop=(--stop-after "$t")
        status=0
        "$BIN/$tool" "$@" "${resume[@]}" --checkpoint "$d/c$k" "${stop[@]}" >"$d/p$k" 2>"$d/p$k.err" || status=$?
        if [[ $t == end ]]; then
            [[ $status == 0 ]] || fail "$name: the last piece exited $status: $(cat "$d/p$k.err")"
            [[ ! -e $d/c$k ]] || fail "$name: a complete run left a checkpoint"
        else
            [[ $status == 3 ]] || fail "$name: --stop-after $t exited $status, expected 3: $(cat "$d/p$k.err")"
            grep -q "^$tool: stopped (--stop-after) after [0-9]* of [0-9]* frames: checkpoint $d/c$k" "$d/p$k.err" ||
                fail "$name: no stop message: $(cat "$d/p$k.err")"
            [[ $(cat "$d"/p? | wc -c) == "$(key "$d/c$k" stream_bytes)" ]] ||
                fail "$name: the pieces up to $k are not stream_bytes long"
        fi
        resume=(--resume "$d/c$k")
    done
    cat "$d"/p? | cmp - "$d/full" || fail "$name: the $k pieces differ from the uninterrupted stream"
    echo "$name: stopped at $stops and resumed: the same stream"
}

chain frictionless dem "0 0.4 1.1" "${short[@]}" --seed 3 --set friction.mu=0 "$uniform"
chain friction dem "0.7 1.5" "${short[@]}" --seed 4 "$uniform"
chain segregated dem "0.5 1.2 1.9" "${short[@]}" --seed 5 "$segregated"
chain text-velocities dem "0.3 1" "${short[@]}" --seed 6 --format text --velocities "$uniform"
chain probe probe "0.6 1.3" "${short[@]}" --seed 7 "${probing[@]}" "$uniform"

# 2. Periodic checkpoints: the last (and the one before) of a complete run.
d=$scratch/periodic
mkdir "$d"
"$BIN/dem" "${short[@]}" --seed 3 --checkpoint "$d/c" --checkpoint-every 0.5 "$uniform" >"$d/full" 2>/dev/null
sample_dt=$(key "$d/full" sample_dt)
for c in "$d/c.prev" "$d/c"; do
    f=$(($(key "$c" stream_frames) - 1))  # the frame after which it was taken
    awk -v f="$f" -v dt="$sample_dt" -v every=0.5 'BEGIN {
        k = int(f * dt / every + 1e-9)  # the multiple of every it answers
        exit !(k >= 1 && f * dt >= k * every - 1e-9 * dt && (f - 1) * dt < k * every) }' ||
        fail "$c: taken after frame $f, not the first at or after a multiple of 0.5 (sample_dt $sample_dt)"
    "$BIN/dem" "${short[@]}" --seed 3 --resume "$c" "$uniform" >"$d/rest" 2>/dev/null
    { head -c "$(key "$c" stream_bytes)" "$d/full"; cat "$d/rest"; } | cmp - "$d/full" ||
        fail "$c: the stream up to its offset, then the resumed run, differ from the uninterrupted stream"
done
echo "periodic checkpoints: on the first frame at or after each multiple; head -c stream_bytes + resumed = the stream"

# 3. SIGTERM while running, once the stream holds a frame: the signal then
# lands between frames, past the equilibration.
# has_frames FILE RESUMED: whether the stream in FILE holds a frame. A
# resumed run writes no header; a fresh one writes its header at once
# (stdout is unbuffered), before it equilibrates, and its frames in blocks
# later: a SIGTERM in between would stop it before any frame.
has_frames() {
    local f=$1 resumed=$2 end
    [[ -s $f ]] || return 1
    [[ $resumed == 1 ]] && return 0
    end=$(grep -a -b -m1 '^end_header$' "$f" | cut -d: -f1)
    [[ -n $end ]] && (($(stat -c %s "$f") > end + ${#end_header_line}))
}
end_header_line=$'end_header\n'

# sigterm NAME TOOL KILLS ARGS...
sigterm() {
    local name=$1 tool=$2 kills=$3
    shift 3
    local d=$scratch/$name k status
    mkdir "$d"
    "$BIN/$tool" "$@" >"$d/full" 2>/dev/null
    local resume=()
    for ((k = 1; k <= kills; k++)); do
        "$BIN/$tool" "$@" "${resume[@]}" --checkpoint "$d/c$k" >"$d/p$k" 2>"$d/p$k.err" &
        local pid=$!
        await 60 0.01 has_frames "$d/p$k" $((k > 1)) || true  # else the exit status says what went wrong
        kill -TERM "$pid"
        status=0
        wait "$pid" || status=$?
        [[ $status == 3 ]] || fail "$name: SIGTERM $k: exit $status, expected 3 (did it finish first?): $(cat "$d/p$k.err")"
        [[ $(grep -c "^$tool: stopped by SIGTERM after [0-9]* of [0-9]* frames: checkpoint $d/c$k" "$d/p$k.err") == 1 ]] ||
            fail "$name: SIGTERM $k: no one-line message: $(cat "$d/p$k.err")"
        resume=(--resume "$d/c$k")
    done
    "$BIN/$tool" "$@" "${resume[@]}" >"$d/p$k" 2>/dev/null
    cat "$d"/p? | cmp - "$d/full" || fail "$name: the pieces differ from the uninterrupted stream"
    echo "$name: stopped by SIGTERM $kills times and resumed: the same stream"
}

# Runs of 0.5 to 1.5 s in either build, so that the signal comes while the
# run goes on however late the loop above sees the frame: 60 time units take
# 0.13 s in Release, and once a run finished before the SIGTERM came (a
# loaded machine, session 18); 300 take 0.65 s there, 60 take 1.3 s under
# the sanitizers.
long=300
! sanitized || long=60
sigterm sigterm-dem dem 2 --no-progress --equilibrate 0.5 --duration $long --seed 8 "$uniform"
sigterm sigterm-probe probe 1 --no-progress --equilibrate 0.5 --duration $long --seed 9 "${probing[@]}" "$uniform"
