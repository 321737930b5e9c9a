#!/bin/bash
# The paper's Test 10 through scripts/posts_singletons.sh: in `posts`,
# singleton removal turns correctly found obstacle points (knee-high stakes
# found in a single window) into ground. At 160 x 120 to keep it quick;
# fails if found stakes stop being single windows, or the removal stops
# removing them.
set -u
. "$(dirname "$0")/../lib/tool.sh"
TL_TOOL=$tool bash "$src/scripts/posts_singletons.sh" --out "$tmp/posts" --size 160x120 \
    --check >"$tmp/o" 2>&1
expect 0 $? "$tmp/o" "singleton removal off" "singleton removal on" "found obstacle erased" \
    "check: singleton removal erased"
cat "$tmp/o"
if [ $fails -ne 0 ]; then
    echo "FAIL: $fails checks failed"
    exit 1
fi
echo "PASS: singleton removal erases found posts"
