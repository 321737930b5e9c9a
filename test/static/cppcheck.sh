#!/bin/bash
# cppcheck over the core, the port layer and the tools (C99), clean: any
# warning fails. What is suppressed, and why, is in .cppcheck-suppressions
# at the top of the tree (one reason per line). Skipped without cppcheck
# (scripts/setup.sh installs it).
set -u
src=${TL_SOURCE_DIR:-$(cd "$(dirname "$0")/../.." && pwd)}
if ! command -v cppcheck >/dev/null 2>&1; then
    echo "SKIP: cppcheck is not installed (apt-get install cppcheck)"
    exit 77
fi
cd "$src" || exit 1
files=$(ls src/*.c src/*/*.c port/*/*.c tools/*.c tools/*/*.c)
out=$(mktemp)
trap 'rm -f "$out"' EXIT
cppcheck --std=c99 --language=c --enable=warning,portability,performance --inline-suppr \
    --quiet --error-exitcode=1 -j 2 -I include -I src -I tools -D__GNUC__ \
    --suppressions-list=.cppcheck-suppressions $files >"$out" 2>&1
rc=$?
cat "$out"
if [ $rc -ne 0 ] || [ -s "$out" ]; then
    echo "FAIL: cppcheck reported the above ($(cppcheck --version))"
    exit 1
fi
echo "PASS: cppcheck clean over $(echo "$files" | wc -w) files ($(cppcheck --version))"
