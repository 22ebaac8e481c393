#!/usr/bin/env bash
# Issue 8: every entry of the hostile-input catalogue (tests/hostile/catalogue.tsv)
# through every command of its role, i.e. every tool that reads that kind of
# input. Each command must exit with the entry's status; a failure must be
# one "TOOL: error: ..." line matching the entry's regex and, for a refusal
# (exit 2), naming the file; and nothing may crash (a signal, a sanitizer
# report), hang (20 s) or, in a build without AddressSanitizer (whose shadow
# memory ulimit -v forbids), need more than 1 GiB of address space. Every
# failure is listed, then the test fails.
#
# What runs where: the Release build runs every entry through every command
# of its role (521 runs). The sanitizer build (VT_SANITIZE), where a run
# costs ~0.12 s of start-up and leak check instead of ~0.01 s, runs every
# entry through one command of its role, in turn: the k-th entry of a role
# (k = 0, 1, ... in catalogue order) through its command k mod n, n the
# role's commands, and every command for a role of fewer than n entries; so
# every entry and every command of a role still runs sanitized (251 runs,
# about half). VT_HOSTILE_ALL=1 runs them all there too.
source "$2/tests/support/cli-test.sh" "$@"
hostile=$SRC/tests/hostile data=$SRC/tests/data
bash "$hostile/generate.sh" "$scratch/gen"
limit_kib= rotate=
if sanitized; then
    [[ ${VT_HOSTILE_ALL:-0} == 1 ]] || rotate=1
else
    limit_kib=$((1 << 20))
fi

# The commands of each role, one a line; %F is the entry's file, %D
# tests/data, %H tests/hostile. The other inputs are valid fixtures, so that
# the entry is what a command refuses.
declare -A role
role[trajectory]='cellify --blocks 2 %F
bedstats --blocks 2 %F'
role[cellify]='cellify --blocks 2 %F'
# One block per frame pair: the table the announced frames would make.
role[cellify-many-blocks]='cellify --block-frames 1 %F'
role[bedstats]='bedstats --blocks 2 %F'
role[counts]='einstein %F
einstein --base %F %D/einstein-flags-probe-a.counts
einstein --base %D/einstein-flags-base.counts %F'
role[counts-base]='einstein %F
einstein --base %F %D/einstein-flags-probe-a.counts'
role[counts-flow]='einstein %F'
role[counts-probe]='einstein --base %D/einstein-flags-base.counts %F'
# A probe of the base of the same overflowing grid.
role[probe-of-overflow-base]='einstein --base %H/overflow-base.counts %F'
role[counts-replica]='einstein %D/einstein-flags-base.counts %F
einstein --base %D/einstein-flags-base.counts --base %F %D/einstein-flags-probe-a.counts
einstein --base %D/einstein-flags-base.counts %F'
# The file as its own replica: every experiment key is compared.
role[counts-twice]='einstein %F %F'
role[counts-replica-ok]='einstein %D/einstein-flags-base.counts %F
einstein --base %D/einstein-flags-base.counts --base %F %D/einstein-flags-probe-a.counts'
role[flow]='probe --flow %F --cells 2,2 --f-over-mg 0.1 --no-progress --duration 0.01 --equilibrate 0 %H/good-5x5.ini
correct --flow %F %D/extrap-golden.teff'
role[temps]='extrap %F
extrap %D/extrap-f0.1.temps %F'
role[temps-alone]='extrap %F'
role[temps-replica]='extrap %D/extrap-f0.1.temps %F'
role[teff]='correct --flow %D/correct-flow.tsv %F'
role[scene]='dem --describe %F
dem --no-progress --duration 0.01 --equilibrate 0 %F
probe --direction 0,1 --cells 1,1 --f-over-mg 0.1 --no-progress --duration 0.01 --equilibrate 0 %F'
# The scene's own run length, without the quick runs' overrides (timeout 20
# ends what is not refused).
role[scene-time]='dem --describe %F
dem --no-progress %F
probe --direction 0,1 --cells 1,1 --f-over-mg 0.1 --no-progress %F'
role[scene-run]='dem --no-progress --duration 0.01 --equilibrate 0 %F
probe --direction 0,1 --cells 1,1 --f-over-mg 0.1 --no-progress --duration 0.01 --equilibrate 0 %F'

failures=() entries=0 runs=0
declare -A seen total  # entries of each role so far, and in all
while IFS=$'\t' read -r file name _; do
    [[ -z $file || $file == \#* ]] || total[$name]=$((${total[$name]:-0} + 1))
done <"$hostile/catalogue.tsv"
# check FILE CODE REGEX WORDS...: runs one command and records what is wrong with it.
# (Bash builtins only, but for the run itself: a fork costs ~5 ms here.)
check() {
    local file=$1 code=$2 regex=$3 tool=$4 rc=0 words=()
    shift 3
    local w
    for w in "$@"; do
        w=${w//%F/$file} w=${w//%D/$data} w=${w//%H/$hostile}
        words+=("$w")
    done
    words[0]=$BIN/$tool
    (
        [[ -z $limit_kib ]] || ulimit -v "$limit_kib"
        exec timeout 20 "${words[@]}"
    ) >"$scratch/out" 2>"$scratch/err" </dev/null || rc=$?
    runs=$((runs + 1))
    local what="${*//$SRC\//} (${file##*/}):" line= first= l err=
    # stderr's first line, first "TOOL: error: " line, and whether and how a sanitizer reported
    local reported=0 sanitizer=
    while IFS= read -r l || [[ -n $l ]]; do
        [[ -n $first ]] || first=${l:0:300}
        [[ -n $line || $l != "$tool: error: "* ]] || line=$l
        [[ ! $l =~ runtime\ error:|AddressSanitizer|LeakSanitizer ]] || reported=1
        [[ -n $sanitizer || ! $l =~ runtime\ error:|Sanitizer ]] || sanitizer=$l
    done <"$scratch/err"
    if [[ $rc -eq 124 ]]; then failures+=("$what hangs (killed after 20 s)"); return; fi
    if [[ $rc -gt 128 ]]; then failures+=("$what killed by signal $((rc - 128))"); return; fi
    if ((reported)); then
        failures+=("$what sanitizer report: $sanitizer")
        return
    fi
    if [[ $rc -ne $code ]]; then
        failures+=("$what exit $rc, expected $code: $first")
        return
    fi
    if [[ $code -eq 0 ]]; then
        # Data that is accepted must not come out as an infinity (SPEC §5).
        if [[ $tool != dem && $tool != probe ]] && grep -qiwE -- '-?inf(inity)?' "$scratch/out"; then
            failures+=("$what accepted, but an inf is in the output")
        fi
        return
    fi
    if [[ -z $line ]]; then failures+=("$what no '$tool: error: ' line: $first"); return; fi
    # A runtime failure (exit 1) names its own place instead: the step and the particle.
    [[ $code -ne 2 || $line == *"${file##*/}"* ]] || failures+=("$what the message does not name the file: $line")
    [[ $line =~ $regex ]] || failures+=("$what the message does not match /$regex/: $line")
}

while IFS=$'\t' read -r file name code regex _; do
    [[ -z $file || $file == \#* ]] && continue
    [[ -n ${role[$name]:-} ]] || { failures+=("catalogue: $file: unknown role '$name'"); continue; }
    case $file in
        gen/*) path=$scratch/$file ;;
        *) path=$hostile/$file ;;
    esac
    [[ -e $path ]] || { failures+=("catalogue: $file does not exist"); continue; }
    [[ $regex == - ]] && regex=
    entries=$((entries + 1))
    mapfile -t cmds <<<"${role[$name]}"
    k=${seen[$name]:-0} seen[$name]=$((${seen[$name]:-0} + 1))
    [[ -z $rotate || ${total[$name]} -lt ${#cmds[@]} ]] || cmds=("${cmds[k % ${#cmds[@]}]}")
    for c in "${cmds[@]}"; do
        read -ra cmd <<<"$c"
        check "$path" "$code" "$regex" "${cmd[@]}"
    done
done <"$hostile/catalogue.tsv"

if [[ ${#failures[@]} -gt 0 ]]; then
    printf 'FAIL: %s\n' "${failures[@]}" >&2
    echo "${#failures[@]} of $runs runs failed ($entries catalogue entries)" >&2
    exit 1
fi
echo "$entries catalogue entries, $runs runs${rotate:+ (one command of its role per entry, in turn)}: every exit, message and limit as expected${limit_kib:+ (ulimit -v $limit_kib KiB)}"
