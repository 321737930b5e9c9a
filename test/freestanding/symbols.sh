#!/usr/bin/env bash
# The core archive may only call memset/memcpy/memmove/memcmp and integer
# compiler-runtime helpers (plus the stack protector if the toolchain adds
# it). Anything else -- malloc/free, stdio, clocks, libm, soft-float helpers
# -- fails, naming the object that references it.
#   symbols.sh <nm> <libtravlearn.a> [--sanitizer]
# --sanitizer also accepts __asan_*/__ubsan_* (an ASan+UBSan build).
set -u
nm=${1:-}
archive=${2:-}
sanitizer=${3:-}
if [ -z "$nm" ] || ! command -v "$nm" >/dev/null 2>&1; then
    echo "SKIP: no nm tool (binutils) found: '$nm'"
    exit 77
fi
if [ ! -f "$archive" ]; then
    echo "FAIL: core archive '$archive' does not exist (build first)"
    exit 1
fi

# POSIX format with the member name: "<archive>[<member>]: <symbol> <type> ..."
defined=$("$nm" -A -P -g --defined-only "$archive" 2>/dev/null | awk '{print $2}' | sort -u)
undefined=$("$nm" -A -P -u "$archive") || { echo "FAIL: $nm cannot read $archive"; exit 1; }

allowed_exact=" memset memcpy memmove memcmp __stack_chk_fail __stack_chk_fail_local __stack_chk_guard _GLOBAL_OFFSET_TABLE_ "
# Integer helpers only: soft-float helpers (__adddf3, __floatsidf, ...) are
# floating point and stay forbidden.
allowed_re='^(__(u?div|u?mod|udivmod|divmod)[sdt]i[34]|__(ashl|ashr|lshr)[sdt]i3|__mul[sdt]i3|__(mulv|addv|subv|negv|absv)[sdt]i[23]|__mulo[sdt]i4|__(clz|ctz|ffs|popcount|parity)[sdt]i2|__bswap[sd]i2|__u?cmp[dt]i2|__neg[dt]i2|__aeabi_(u?idiv|u?idivmod|u?ldivmod|llsl|llsr|lasr|lmul|u?lcmp|memcpy[48]?|memmove[48]?|memset[48]?|memclr[48]?|u(read|write)[48]|unwind_cpp_pr[012])|__riscv_(save|restore)_[0-9]+)$'
sanitizer_re='^__(asan|ubsan|sanitizer|lsan)_'

bad=0
seen=0
while read -r where sym _; do
    [ -n "$sym" ] || continue
    seen=$((seen + 1))
    if printf '%s\n' "$defined" | grep -qxF -- "$sym"; then continue; fi   # internal to the core
    case "$allowed_exact" in *" $sym "*) continue ;; esac
    if printf '%s\n' "$sym" | grep -qE -- "$allowed_re"; then continue; fi
    if [ "$sanitizer" = "--sanitizer" ] && printf '%s\n' "$sym" | grep -qE -- "$sanitizer_re"; then continue; fi
    echo "FAIL: ${where%:} references '$sym' (the core may only use memset/memcpy/memmove/memcmp)"
    bad=$((bad + 1))
done <<< "$undefined"

members=$("$nm" -A -P "$archive" 2>/dev/null | sed -n 's/^[^[]*\[\([^]]*\)\]:.*/\1/p' | sort -u | wc -l)
if [ "$members" -eq 0 ]; then
    echo "FAIL: $archive holds no objects with symbols"
    exit 1
fi
if [ $bad -ne 0 ]; then
    echo "freestanding_symbols: $bad forbidden reference(s)"
    exit 1
fi
echo "freestanding_symbols: OK ($members objects; external references:" \
    "$(printf '%s\n' "$undefined" | awk '{print $2}' | sort -u | grep -vxF -f <(printf '%s\n' "$defined") | tr '\n' ' '))"
