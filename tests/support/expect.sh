# Sourced by the CLI tests after cli-test.sh (scratch, fail): run a command
# and check how it ended. The command's stdout and stderr go to scratch/out
# and scratch/err; patterns are grep's basic regular expressions.

# expect CODE PATTERN CMD...: CMD exits with CODE and its stderr matches PATTERN.
expect() {
    local code=$1 pattern=$2 rc=0
    shift 2
    "$@" > "$scratch/out" 2> "$scratch/err" || rc=$?
    [ "$rc" = "$code" ] || fail "$* exited $rc, expected $code; stderr: $(cat "$scratch/err")"
    grep -q -- "$pattern" "$scratch/err" || fail "$*: stderr lacks '$pattern': $(cat "$scratch/err")"
}

# refused TOOL PATTERN ARGS...: $BIN/TOOL ARGS is refused as bad input or
# usage within 10 s (a refusal is immediate; 124 means it hung): exit 2, an
# error line 'TOOL: error: ...', PATTERN on stderr, and no data on stdout (a
# header comment at most).
refused() {
    local tool=$1 pattern=$2
    shift 2
    expect 2 "$pattern" timeout 10 "$BIN/$tool" "$@"
    grep -q "^$tool: error: " "$scratch/err" || fail "$tool $*: no '$tool: error:' line: $(cat "$scratch/err")"
    ! grep -q '^[^#]' "$scratch/out" || fail "$tool $*: wrote data to stdout"
}
