#!/bin/bash
# Every tool that is built (tests/support/built-tools.sh) refuses an unknown
# option with exit 2 and one "TOOL: error: unrecognised option" line that
# quotes it, also when the option holds Boost's placeholders (%option%,
# %canonical_option%), on which Boost's own message never ends; and a value
# holding one (dem --duration=%value%). Each run is given 10 s.
set -euo pipefail
BIN=$1 SRC=$2
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

# refused TOOL PATTERN ARGS...: TOOL ARGS exits 2 within 10 s, its stderr is
# one "TOOL: error: " line holding PATTERN, its stdout is empty.
refused() {
    local tool=$1 pattern=$2 rc=0
    shift 2
    timeout 10 "$BIN/$tool" "$@" >"$scratch/out" 2>"$scratch/err" </dev/null || rc=$?
    [ "$rc" -ne 124 ] || fail "$tool $*: no answer in 10 s"
    [ "$rc" -eq 2 ] || fail "$tool $*: exit $rc, expected 2: $(cat "$scratch/err")"
    [ "$(wc -l <"$scratch/err")" -eq 1 ] && grep -q "^$tool: error: " "$scratch/err" ||
        fail "$tool $*: expected one '$tool: error:' line, found: $(cat "$scratch/err")"
    grep -qF -- "$pattern" "$scratch/err" || fail "$tool $*: stderr does not hold \"$pattern\": $(cat "$scratch/err")"
    [ ! -s "$scratch/out" ] || fail "$tool $*: wrote to stdout"
}

[ -x "$BIN/dem" ] || fail "no $BIN/dem"
checked=0
for name in $(bash "$SRC/tests/support/built-tools.sh" "$BIN" "$SRC"); do
    for option in --no-such-option '--x%canonical_option%' '--x%option%%original_token%'; do
        refused "$name" "unrecognised option '$option'" "$option"
    done
    checked=$((checked + 1))
done
refused dem "the argument ('%value%') for option '--duration' is invalid" --duration=%value%
refused dem "the argument ('x%canonical_option%') for option '--duration' is invalid" --duration 'x%canonical_option%'
echo "ok: $checked tools"
