#!/bin/bash
# dem refuses bad scenes with exit 2 and a message naming the key: an
# unknown key, a missing required key, a contradictory pair (k and e), a
# bad --set, too few steps per contact; nothing on stdout.
source "$2/tests/support/cli-test.sh" "$@"
scene=$SRC/pipelines/scenes/uniform.ini

# expect_refusal WHAT PATTERN ARGS...: dem ARGS exits 2, says PATTERN on stderr, writes nothing on stdout.
expect_refusal() {
    local what=$1 pattern=$2; shift 2
    local rc=0
    "$BIN/dem" --no-progress --duration 0.1 "$@" >"$scratch/out" 2>"$scratch/err" || rc=$?
    [ "$rc" -eq 2 ] || fail "$what: exit $rc, expected 2 (stderr: $(cat "$scratch/err"))"
    grep -q '^dem: error: ' "$scratch/err" || fail "$what: no 'dem: error:' line: $(cat "$scratch/err")"
    grep -qF -- "$pattern" "$scratch/err" || fail "$what: stderr does not name '$pattern': $(cat "$scratch/err")"
    [ ! -s "$scratch/out" ] || fail "$what: wrote to stdout"
}

# Unknown key, with its line (line 1 of the copy is the extra one, under [vessel]).
sed 's/^\[vessel\]$/[vessel]\ncolour = red/' "$scene" >"$scratch/unknown.ini"
line=$(grep -n '^colour = red$' "$scratch/unknown.ini" | cut -d: -f1)
expect_refusal "unknown key" "unknown.ini:$line: unknown key 'vessel.colour'" "$scratch/unknown.ini"

# Missing required key.
grep -v '^width = ' "$scene" >"$scratch/missing.ini"
expect_refusal "missing key" "missing required key 'vessel.width'" "$scratch/missing.ini"
grep -v '^count = ' "$scene" >"$scratch/nocount.ini"
expect_refusal "missing count" "'particles.count'" "$scratch/nocount.ini"

# Contradictory pair: both k and e.
sed 's/^\[contact\]$/[contact]\ne = 0.8/' "$scene" >"$scratch/both.ini"
expect_refusal "k and e" "contact.k" "$scratch/both.ini"
expect_refusal "k and e" "contact.e" "$scratch/both.ini"
expect_refusal "k and tc by --set" "contact.tc" --set contact.tc=0.04 "$scene"

# Overrides.
expect_refusal "unknown --set key" "friction.muu" --set friction.muu=0 "$scene"
expect_refusal "malformed --set" "section.key=value" --set friction.mu "$scene"
expect_refusal "bad value" "friction.mu" --set friction.mu=lots "$scene"
expect_refusal "steps per contact" "run.steps_per_contact" --set run.steps_per_contact=5 "$scene"

# No scene, a missing file, an unknown option.
expect_refusal "no scene" "scene"
expect_refusal "missing file" "$scratch/nonexistent.ini" "$scratch/nonexistent.ini"
expect_refusal "unknown option" "frobnicate" --frobnicate "$scene"
expect_refusal "bad format" "--format" --format xml "$scene"

# And the scene itself is fine.
"$BIN/dem" --no-progress --duration 0.01 "$scene" >"$scratch/ok" 2>"$scratch/err" || fail "the paper scene is refused: $(cat "$scratch/err")"
echo "ok"
