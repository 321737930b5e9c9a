#!/bin/bash
# The core's stack is bounded and it never recurses, on this machine's gcc:
# every src/ file compiled as the build does (-std=c99 -O2, freestanding)
# with -fstack-usage -fcallgraph-info=su, then callgraph.awk checks every
# function's frame (at most 1024 bytes, statically bounded), that the call
# graph has no cycle, and that the deepest call chain needs at most 4096
# bytes; it prints the largest frames and the deepest chain. First it checks
# itself on a file that recurses (that must fail). core_baremetal.sh does
# the same for a Cortex-M7.
set -u
src=${TL_SOURCE_DIR:-$(cd "$(dirname "$0")/../.." && pwd)}
cc=${TL_STACK_CC:-gcc}
if ! command -v "$cc" >/dev/null 2>&1; then
    echo "SKIP: $cc is not installed"
    exit 77
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$src/test/reliability/core_objects.inc"

# Self-check: a recursion through two functions must be found.
mkdir -p "$tmp/self"
cat >"$tmp/self/r.c" <<'C'
int tl_b(int n);
int tl_a(int n) { return n > 0 ? tl_b(n - 1) + 1 : 0; }
int tl_b(int n) { volatile char pad[64]; pad[0] = (char)n; return n > 0 ? tl_a(n - 1) + pad[0] : 0; }
C
(cd "$tmp/self" && "$cc" -std=c99 -O1 -fno-inline -fstack-usage -fcallgraph-info=su -c r.c) || exit 1
if awk -v fn_limit=1024 -v path_limit=4096 -f "$src/test/reliability/callgraph.awk" \
        "$tmp"/self/*.su "$tmp"/self/*.ci >"$tmp/self.out" 2>&1 ||
        ! grep -q "recursion: tl_" "$tmp/self.out"; then
    cat "$tmp/self.out"
    echo "FAIL: the call-graph check did not find a recursion it must find"
    exit 1
fi

tl_core_objects "$tmp/core" "$cc" -O2 || exit 1
awk -v fn_limit=1024 -v path_limit=4096 -f "$src/test/reliability/callgraph.awk" \
    "$tmp"/core/*.su "$tmp"/core/*.ci || { echo "FAIL: see above ($cc)"; exit 1; }
echo "PASS: the core's stack is bounded and it has no recursion ($cc -O2, $(uname -m))"
