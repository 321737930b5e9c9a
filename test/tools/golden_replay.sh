#!/bin/bash
# Golden replay: `travlearn replay --verify` on the committed log passes, and
# the per-frame digests it prints equal the committed ones, byte for byte.
# Regenerate both only in a commit that says why (test/golden/README.md).
set -u
. "$(dirname "$0")/../lib/tool.sh"
log=$golden_log
want=$src/test/golden/scenario8.digests

run replay "$log" --verify >"$tmp/out" 2>"$tmp/err"
rc=$?
if grep -q "capacities differ" "$tmp/err"; then
    echo "SKIP: this build's capacities differ from the golden log's:"
    cat "$tmp/err"
    exit 77
fi
if [ $rc -ne 0 ]; then
    echo "FAIL: replay --verify exited $rc"
    cat "$tmp/out" "$tmp/err"
    exit 1
fi
grep '^frame ' "$tmp/out" >"$tmp/digests"
if ! diff -u "$want" "$tmp/digests"; then
    echo "FAIL: the printed digests differ from $want"
    exit 1
fi
n=$(wc -l <"$tmp/digests")
if [ "$n" -lt 1 ]; then
    echo "FAIL: no digests printed"
    exit 1
fi
echo "PASS: $n frames replayed and verified; digests equal $want"
