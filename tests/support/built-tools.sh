#!/usr/bin/env bash
# The tools of the tree that are built in BIN, one name a line: tools/NAME.cpp
# as NAME, tests/gen/NAME.cpp as gen-NAME (the CLI tests that hold for every
# tool iterate over these).
# Usage: tests/support/built-tools.sh BIN SRC
set -euo pipefail
bin=$1 src=$2
for file in "$src"/tools/*.cpp "$src"/tests/gen/*.cpp; do
    [[ -e $file ]] || continue
    name=$(basename "$file" .cpp)
    [[ $file != */tests/gen/* ]] || name=gen-$name
    [[ ! -x $bin/$name ]] || echo "$name"
done
