#!/bin/bash
# Every tool that is built (tests/support/built-tools.sh) refuses an unknown
# option with exit 2 and one "TOOL: error: unrecognised option" line that
# quotes it, also when the option holds Boost's placeholders (%option%,
# %canonical_option%), on which Boost's own message never ends; and a value
# holding one (dem --duration=%value%). Each run is given 10 s.
source "$2/tests/support/cli-test.sh" "$@"
source "$SRC/tests/support/expect.sh"

# refused_alone TOOL PATTERN ARGS...: refused (expect.sh: exit 2 within 10 s,
# a "TOOL: error: " line holding PATTERN), and that line is all of stderr,
# and stdout is empty.
refused_alone() {
    refused "$@" </dev/null
    [ "$(wc -l <"$scratch/err")" -eq 1 ] || fail "$1 ${*:3}: expected one line on stderr, found: $(cat "$scratch/err")"
    [ ! -s "$scratch/out" ] || fail "$1 ${*:3}: wrote to stdout"
}

[ -x "$BIN/dem" ] || fail "no $BIN/dem"
checked=0
for name in $(bash "$SRC/tests/support/built-tools.sh" "$BIN" "$SRC"); do
    for option in --no-such-option '--x%canonical_option%' '--x%option%%original_token%'; do
        refused_alone "$name" "unrecognised option '$option'" "$option"
    done
    checked=$((checked + 1))
done
refused_alone dem "the argument ('%value%') for option '--duration' is invalid" --duration=%value%
refused_alone dem "the argument ('x%canonical_option%') for option '--duration' is invalid" --duration 'x%canonical_option%'
echo "ok: $checked tools"
