#!/usr/bin/env bash
# Whether two campaigns of the same seeds gave the same results: the same
# files under OUT, and byte for byte the same tables and run counts but for
# the provenance lines that name paths and command lines (they differ with
# OUT and BUILD). Logs are not compared: they hold wall times.
# Usage: tests/support/same-campaign.sh OUT_A OUT_B; says what differs on
# stderr and exits 1, or exits 0.
set -euo pipefail
a=$1 b=$2
# -a: the counts are binary after their header; the same bytes pass the same
# filter in both, so only header lines can be dropped.
strip() { grep -av -e '^# command ' -e '^# program ' -e '_file ' "$1"; }
files() { (cd "$1" && find . -type f | sort); }

if ! diff <(files "$a") <(files "$b") > /dev/null; then
    echo "same-campaign: $a and $b hold different files:" >&2
    diff <(files "$a") <(files "$b") | head >&2
    exit 1
fi
status=0
for t in flow.tsv temps.tsv teff.tsv t0.tsv $(cd "$a" && ls base/*.counts probe/*.counts); do
    if ! cmp -s <(strip "$a/$t") <(strip "$b/$t"); then
        echo "same-campaign: $t differs between $a and $b" >&2
        diff <(strip "$a/$t") <(strip "$b/$t") | head -5 | cut -c1-200 >&2 || true
        status=1
    fi
done
exit $status
