# Sourced by the checkpoint tests (tests/cli/checkpoint_*.sh) with their
# arguments BIN SRC: a scratch directory removed on exit, the paper scenes,
# fail, and key (a header value of a checkpoint or stream).
BIN=$1 SRC=$2
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
uniform=$SRC/pipelines/scenes/uniform.ini segregated=$SRC/pipelines/scenes/segregated.ini
fail() { echo "FAIL: $*" >&2; exit 1; }
key() { sed -n "/^end_header\$/q; s/^$2 //p" "$1"; }
