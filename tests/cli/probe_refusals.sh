#!/usr/bin/env bash
# probe refuses, with exit 2 and a message, every bad choice of forced cells.
source "$2/tests/support/cli-test.sh" "$@"
scene=$SRC/pipelines/scenes/uniform.ini

# A flow table by hand: cell (5,5) has a direction, (6,9) is flagged.
{
    printf '# vibrotemp-flow 1\n# scene.cells.ell 1\n# scene.cells.nx 11\n# scene.cells.ny 13\n# scene.cells.frame vessel\n'
    printf '# grid 11 13 1 vessel\n'
    printf 'i\tj\toccupancy\tJx\tJx_err\tJy\tJy_err\tPxout\tPyout\tex\tey\tPperp\tPperp_err\tflag\n'
    printf '5\t5\t100\t0.1\t0.01\t0\t0.01\t0.2\t0.2\t0\t1\t0.2\t0.01\tok\n'
    printf '6\t9\t100\t0\t0.01\t0\t0.01\t0.2\t0.2\tnan\tnan\tnan\tnan\tflow_unresolved\n'
} > "$scratch/flow.tsv"

expect_refusal() {  # expected-message, then the probe arguments
    local want=$1; shift
    local rc=0
    "$BIN/probe" --duration 0.01 --equilibrate 0 "$@" "$scene" > "$scratch/out" 2> "$scratch/err" || rc=$?
    if [[ $rc -ne 2 ]]; then echo "FAIL: probe $* exited $rc, expected 2"; cat "$scratch/err"; exit 1; fi
    if ! grep -q -- "$want" "$scratch/err"; then echo "FAIL: probe $*: no '$want' in:"; cat "$scratch/err"; exit 1; fi
    grep -q '^probe: error: ' "$scratch/err" || { echo "FAIL: message not 'probe: error: ...'"; exit 1; }
}

expect_refusal "is not in the flow table" --flow "$scratch/flow.tsv" --cells "4,4" --f-over-mg 0.1
# The grid key is the flow's grid (cellify --nx 12 on this scene): it must be the scene's.
sed 's/^# grid 11 13 1 vessel$/# grid 12 13 1 vessel/' "$scratch/flow.tsv" > "$scratch/nx12.tsv"
expect_refusal "nx12.tsv: its grid (nx ny ell frame: 12 13 1 vessel) differs from the grid of $scene (11 13 1 vessel)" \
    --flow "$scratch/nx12.tsv" --cells "5,5" --f-over-mg 0.1
grep -v '^# grid ' "$scratch/flow.tsv" > "$scratch/nogrid.tsv"
expect_refusal "nogrid.tsv: header has no 'grid' line" --flow "$scratch/nogrid.tsv" --cells "5,5" --f-over-mg 0.1
expect_refusal "has no flow direction (flag 'flow_unresolved')" --flow "$scratch/flow.tsv" --cells "6,9" --f-over-mg 0.1
expect_refusal "is outside the 11x13 grid" --direction 1,0 --cells "12,3" --f-over-mg 0.1
expect_refusal "are 2 cells apart (Chebyshev)" --direction 1,0 --cells "4,4 6,5" --f-over-mg 0.1
expect_refusal "f-over-mg must be > 0" --direction 1,0 --cells "4,4" --f-over-mg 0
expect_refusal "f-over-mg must be > 0" --direction 1,0 --cells "4,4" --f-over-mg -0.2
expect_refusal "exactly one of --flow" --cells "4,4" --f-over-mg 0.1
expect_refusal "expected 'i,j i,j ...'" --direction 1,0 --cells "4;4" --f-over-mg 0.1
expect_refusal "nonzero" --direction 0,0 --cells "4,4" --f-over-mg 0.1

# Accepted: the header records each forced cell with its direction and f/mg.
"$BIN/probe" --duration 0.01 --equilibrate 0 --format text --flow "$scratch/flow.tsv" --cells "5,5" --f-over-mg 0.4 \
    "$scene" > "$scratch/ok.traj" 2> "$scratch/err"
grep -qx 'force_cell 5 5 0 1 0.4' "$scratch/ok.traj" || { echo "FAIL: force_cell line missing"; head -60 "$scratch/ok.traj"; exit 1; }
# --skip-unresolved drops the flagged cell and says so in the header.
"$BIN/probe" --duration 0.01 --equilibrate 0 --format text --flow "$scratch/flow.tsv" --cells "5,5 6,9" --f-over-mg 0.4 \
    --skip-unresolved "$scene" > "$scratch/skip.traj" 2> "$scratch/err"
grep -qx 'skipped_cell 6 9 flow_unresolved' "$scratch/skip.traj" || { echo "FAIL: skipped_cell line missing"; exit 1; }
[[ $(grep -c '^force_cell' "$scratch/skip.traj") -eq 1 ]] || { echo "FAIL: expected one force_cell line"; exit 1; }
"$BIN/probe" --help > /dev/null
echo "probe refusals: ok"
