# Sourced first by the CLI tests (tests/cli/*.sh) with their arguments, as
# `source "$2/tests/support/cli-test.sh" "$@"`: CTest runs each as
# `bash TEST BIN SRC` (the binaries' folder, the source tree). Sets strict
# mode, BIN and SRC, a scratch directory removed on exit, and fail.
set -euo pipefail
BIN=$1 SRC=$2
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT

# fail MESSAGE: the test fails, saying why.
fail() { echo "FAIL: $*" >&2; exit 1; }

# await SECONDS POLL COMMAND...: runs COMMAND every POLL seconds until it
# succeeds (status 0), or until SECONDS have passed (status 1).
await() {
    local deadline=$((SECONDS + $1)) poll=$2
    shift 2
    until "$@"; do
        ((SECONDS < deadline)) || return 1
        sleep "$poll"
    done
}

# sanitized: whether BIN is the sanitizer build (VT_SANITIZE), where a run
# costs several times as much (the tests that ask shorten or thin their runs).
sanitized() { grep -q '^VT_SANITIZE:BOOL=ON$' "$BIN/../CMakeCache.txt" 2>/dev/null; }
