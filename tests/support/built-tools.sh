#!/usr/bin/env bash
# The tools of the tree that are built in BIN, one name a line: tools/NAME.cpp
# as NAME, tests/gen/NAME.cpp as gen-NAME, bench/NAME.cpp as bench-NAME (the
# CLI tests that hold for every tool iterate over these).
# Usage: tests/support/built-tools.sh BIN SRC
set -euo pipefail
bin=$1 src=$2
for file in "$src"/tools/*.cpp "$src"/tests/gen/*.cpp "$src"/bench/*.cpp; do
    [[ -e $file ]] || continue
    name=$(basename "$file" .cpp)
    case $file in
    */tests/gen/*) name=gen-$name ;;
    */bench/*) name=bench-$name ;;
    esac
    [[ ! -x $bin/$name ]] || echo "$name"
done
