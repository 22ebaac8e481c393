# Sourced by the checkpoint tests (tests/cli/checkpoint_*.sh) with their
# arguments BIN SRC: cli-test.sh (a scratch directory removed on exit, fail),
# the paper scenes, and key (a header value of a checkpoint or stream).
source "$2/tests/support/cli-test.sh" "$@"
uniform=$SRC/pipelines/scenes/uniform.ini segregated=$SRC/pipelines/scenes/segregated.ini
key() { sed -n "/^end_header\$/q; s/^$2 //p" "$1"; }
