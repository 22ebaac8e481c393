#!/usr/bin/env bash
# dem | cellify stopped and resumed gives the byte-identical counts table
# (issue 8, docs/formats/checkpoint.md):
# 1. stopped by --stop-after twice (with periodic checkpoints on the way),
#    for the uniform scene and for one species of the segregated scene:
#    both exit 3, both checkpoints stand at the same byte, and
#    dem --resume | cellify --resume gives the uninterrupted table;
# 2. the process group stopped by SIGTERM (as Ctrl-C or a killed campaign),
#    then resumed: the same table; cellify alone, counting a file, stopped
#    by SIGTERM and resumed on the rest of the file: the same table;
# 3. pipelines/checkpointed.sh, the campaign's runner: killed by SIGKILL
#    with periodic checkpoints on disk, then run again, it resumes from the
#    latest pair at the same byte (or starts afresh) and gives the same
#    table; given checkpoints of two different frames, or of another seed,
#    it starts afresh, says so in the log, and gives the same table.
source "$2/tests/support/checkpoint-test.sh" "$@"
every=(--checkpoint-every 0.4)

# stops NAME "STOPS" "CELLIFY ARGS" DEM ARGS...
stops() {
    local name=$1 times=$2 counting=$3
    shift 3
    local d=$scratch/$name k=0 t
    mkdir "$d"
    "$BIN/dem" "$@" 2>/dev/null | "$BIN/cellify" $counting >"$d/full" 2>/dev/null
    local dres=() cres=()
    for t in $times end; do
        k=$((k + 1))
        local stop=() status=0
        [[ $t == end ]] || stop=(--stop-after "$t")
        "$BIN/dem" "$@" "${dres[@]}" --checkpoint "$d/d" "${every[@]}" "${stop[@]}" 2>>"$d/err" |
            "$BIN/cellify" $counting "${cres[@]}" --checkpoint "$d/c" "${every[@]}" >"$d/table" 2>>"$d/err" || status=$?
        [[ $t == end ]] && break
        [[ $status == 3 ]] || fail "$name: stopped at $t: exit $status, expected 3: $(cat "$d/err")"
        [[ ! -s $d/table ]] || fail "$name: a stopped cellify wrote a table"
        [[ $(key "$d/d" stream_bytes) == "$(key "$d/c" stream_bytes)" ]] ||
            fail "$name: after the stop at $t, dem's and cellify's checkpoints stand at different bytes"
        dres=(--resume "$d/d") cres=(--resume "$d/c")
    done
    [[ $status == 0 ]] || fail "$name: the last piece exited $status: $(cat "$d/err")"
    cmp "$d/table" "$d/full" || fail "$name: the resumed table differs from the uninterrupted one"
    echo "$name: dem | cellify stopped at $times and resumed: the same table"
}
run=(--no-progress --equilibrate 0.5 --duration 3)
stops uniform "0.5 1.7" "--blocks 8" "${run[@]}" --seed 3 "$uniform"
stops segregated "1.1 2.2" "--blocks 5 --species soft" "${run[@]}" --seed 4 "$segregated"

# 2. SIGTERM to the pipeline's process group, once dem has passed its
# equilibration (cellify has begun its periodic checkpoints).
d=$scratch/sigterm
mkdir "$d"
long=(--no-progress --equilibrate 0.5 --duration 150 "$uniform")
"$BIN/dem" "${long[@]}" --seed 5 2>/dev/null | "$BIN/cellify" >"$d/full" 2>/dev/null
export BIN D=$d
# (The shell outlives the signal, to report the pipeline's status.)
setsid bash -o pipefail -c 'trap : TERM; "$BIN/dem" "$@" --checkpoint "$D/d" --checkpoint-every 5 2>"$D/err1" |
    "$BIN/cellify" --checkpoint "$D/c" --checkpoint-every 5 >"$D/table1" 2>>"$D/err1"' _ "${long[@]}" --seed 5 &
pid=$!
await 60 0.01 test -e "$d/c" || true  # else the pipeline's status says what went wrong
kill -TERM -- -"$pid"
status=0
wait "$pid" || status=$?
[[ $status == 3 ]] || fail "sigterm: the pipeline exited $status, expected 3: $(cat "$d/err1")"
[[ $(key "$d/d" stream_bytes) == "$(key "$d/c" stream_bytes)" ]] || fail "sigterm: the checkpoints stand at different bytes"
"$BIN/dem" "${long[@]}" --seed 5 --resume "$d/d" 2>/dev/null | "$BIN/cellify" --resume "$d/c" >"$d/table" 2>/dev/null
cmp "$d/table" "$d/full" || fail "sigterm: the resumed table differs from the uninterrupted one"
echo "sigterm: dem | cellify stopped by SIGTERM after $(key "$d/c" stream_frames) frames and resumed: the same table"

# cellify counting a file stops at the next frame on SIGTERM; the rest of
# the file after stream_bytes resumes it. The signal goes once the first
# checkpoint (stream time 5 of 150) is on disk; a Release cellify counts
# the whole file in about 0.1 s, so on a loaded machine the count may end
# before the signal lands: exit 0 with the whole table, which says nothing
# of a stop, and the attempt is made again (at most 5 times).
"$BIN/dem" "${long[@]}" --seed 5 >"$d/file.traj" 2>/dev/null
for ((attempt = 1; ; attempt++)); do
    rm -f "$d/f" "$d/f.prev"
    "$BIN/cellify" --checkpoint "$d/f" --checkpoint-every 5 "$d/file.traj" >"$d/ftable" 2>"$d/ferr" &
    pid=$!
    await 60 0.001 test -e "$d/f" || true  # else cellify's status says what went wrong
    kill -TERM "$pid" 2>/dev/null || true  # gone already if the count ended
    status=0
    wait "$pid" || status=$?
    [[ $status == 0 && $attempt -lt 5 ]] || break
    cmp -s <(grep -v '^# command ' "$d/ftable") <(grep -v '^# command ' "$d/full") ||
        fail "cellify of a file: a count that ended before the signal differs from the table"
    echo "cellify of a file: the count ended before the signal (attempt $attempt); again"
done
[[ $status == 3 ]] || fail "cellify of a file: SIGTERM: exit $status, expected 3 (attempt $attempt): $(cat "$d/ferr")"
grep -q "^cellify: stopped by SIGTERM after [0-9]* of 92184 frames: checkpoint $d/f " "$d/ferr" ||
    fail "cellify of a file: no stop message: $(cat "$d/ferr")"
tail -c +$(($(key "$d/f" stream_bytes) + 1)) "$d/file.traj" | "$BIN/cellify" --resume "$d/f" >"$d/ftable" 2>/dev/null
cmp "$d/ftable" "$d/full" || fail "cellify of a file: the resumed table differs"
echo "cellify of a file: stopped by SIGTERM after $(key "$d/f" stream_frames) frames, resumed on the rest: the same table"

# 3. The campaign's runner.
runner=$SRC/pipelines/checkpointed.sh
d=$scratch/runner
mkdir "$d"
# runs CKPT SEED: the runner's table of the long run with this seed
runs() { "$runner" "$1" "$d/log" 5 "$BIN/dem" "${long[@]}" --seed "$2" -- "$BIN/cellify"; }
setsid "$runner" "$d/k" "$d/log" 5 "$BIN/dem" "${long[@]}" --seed 5 -- "$BIN/cellify" >"$d/table" &
pid=$!
await 60 0.01 test -e "$d/k.cellify.prev" || true  # else the run again below says what went wrong
kill -KILL -- -"$pid"
wait "$pid" 2>/dev/null || true
# A checkpoint is renamed to .prev before its successor takes its name, so
# a kill between the two renames leaves the .prev alone, which the runner
# resumes from (a CI run caught that window once, under load).
[[ (-e $d/k.dem || -e $d/k.dem.prev) && (-e $d/k.cellify || -e $d/k.cellify.prev) ]] ||
    fail "runner: no checkpoints after the SIGKILL"
runs "$d/k" 5 >"$d/table" || fail "runner: after the SIGKILL: exit $?: $(cat "$d/log")"
cmp "$d/table" "$scratch/sigterm/full" || fail "runner: the table after the SIGKILL differs"
grep -Eq "^checkpointed.sh: (resuming from $d/k.dem(.prev)? and $d/k.cellify(.prev)? |no two checkpoints)" "$d/log" ||
    fail "runner: neither resumed nor started afresh: $(cat "$d/log")"
echo "runner: killed by SIGKILL and run again: the same table ($(grep '^checkpointed.sh: ' "$d/log" | sed "s|$d/||g"))"

# Checkpoints of two different frames: dem's at 20, cellify's at 40.
"$BIN/dem" "${long[@]}" --seed 5 --checkpoint "$d/m.dem" --stop-after 20 >/dev/null 2>&1 || [[ $? == 3 ]]
"$BIN/dem" "${long[@]}" --seed 5 --stop-after 40 2>/dev/null | "$BIN/cellify" --checkpoint "$d/m.cellify" >/dev/null 2>&1 ||
    [[ $? == 3 ]]
runs "$d/m" 5 >"$d/table" || fail "runner: with mismatched checkpoints: exit $?: $(cat "$d/log")"
grep -q "^checkpointed.sh: no two checkpoints at the same point of the stream: starting afresh" "$d/log" ||
    fail "runner: mismatched checkpoints were not set aside: $(cat "$d/log")"
cmp "$d/table" "$scratch/sigterm/full" || fail "runner: the table after mismatched checkpoints differs"
echo "runner: checkpoints of different frames: started afresh, the same table"

# A consistent pair, but of another seed: refused by the tools, then afresh.
"$BIN/dem" "${long[@]}" --seed 6 --checkpoint "$d/s.dem" --stop-after 20 2>/dev/null |
    "$BIN/cellify" --checkpoint "$d/s.cellify" >/dev/null 2>&1 || [[ $? == 3 ]]
runs "$d/s" 5 >"$d/table" || fail "runner: with another seed's checkpoints: exit $?: $(cat "$d/log")"
grep -q "^dem: error: $d/s.dem: the checkpoint of another run" "$d/log" || fail "runner: no refusal in the log: $(cat "$d/log")"
grep -q "^checkpointed.sh: the checkpoints were refused (above): starting afresh" "$d/log" ||
    fail "runner: did not start afresh after the refusal: $(cat "$d/log")"
cmp "$d/table" "$scratch/sigterm/full" || fail "runner: the table after refused checkpoints differs"
echo "runner: another seed's checkpoints: refused, started afresh, the same table"
