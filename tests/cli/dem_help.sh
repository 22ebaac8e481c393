#!/bin/bash
# Every tool (tests/support/built-tools.sh: tools/, tests/gen/, bench/)
# that is built answers --help with exit 0 and a usage text on stdout.
source "$2/tests/support/cli-test.sh" "$@"

[ -x "$BIN/dem" ] || fail "no $BIN/dem"
checked=0
for name in $(bash "$SRC/tests/support/built-tools.sh" "$BIN" "$SRC"); do
    rc=0
    "$BIN/$name" --help >"$scratch/out" 2>"$scratch/err" </dev/null || rc=$?
    [ "$rc" -eq 0 ] || fail "$name --help exited $rc: $(cat "$scratch/err")"
    [ -s "$scratch/out" ] || fail "$name --help printed nothing on stdout"
    grep -qi 'usage\|example' "$scratch/out" || fail "$name --help shows no usage or example"
    checked=$((checked + 1))
done
echo "ok: $checked tools"
