#!/usr/bin/env bash
# Runs every libFuzzer target of BIN (fuzz-NAME) for SECONDS, one after the
# other (each on one core), on a scratch copy of its seed corpus
# fuzz/corpus/NAME, and prints the executions of each. Limits: 10 s an input
# (a hang), 2 GiB of memory, 512 MiB in one allocation (a hostile size must
# be refused before it is allocated). A crash stops the run: its input is
# kept in OUT_DIR (default out/fuzz) with the command that replays it.
# Usage: fuzz/run.sh BIN SECONDS [OUT_DIR]
set -euo pipefail
bin=$1 seconds=$2 out=${3:-out/fuzz}
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
targets=("$bin"/fuzz-*)
[[ -x ${targets[0]} ]] || { echo "fuzz: error: no fuzz-* target in $bin" >&2; exit 1; }
for target in "${targets[@]}"; do
    name=${target##*/fuzz-}
    mkdir -p "$work/$name"
    cp "$here/corpus/$name"/* "$work/$name/"
    status=0
    "$target" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=512 \
        -print_final_stats=1 -artifact_prefix="$out/$name-" "$work/$name" >"$work/$name.log" 2>&1 || status=$?
    execs=$(awk '/^stat::number_of_executed_units:/ { print $2 }' "$work/$name.log")
    if [[ $status -ne 0 ]]; then
        awk '/^==[0-9]+==|^SUMMARY|runtime error|^artifact_prefix|Test unit written/' "$work/$name.log" >&2
        echo "fuzz: error: fuzz-$name failed after ${execs:-?} executions; replay: $target $out/$name-*" >&2
        exit 1
    fi
    echo "fuzz-$name: $execs executions in $seconds s, corpus $(ls "$work/$name" | wc -l) inputs"
done
