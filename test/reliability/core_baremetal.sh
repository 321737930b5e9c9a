#!/bin/bash
# The core on bare metal: every src/ file built with arm-none-eabi-gcc for a
# Cortex-M7 (Thumb-2, soft float: any floating point would call an
# __aeabi_f*/d* helper, which is refused), and
#  - its text / data / bss printed (arm-none-eabi-size); data and bss must
#    be 0 (no mutable static data: the caller owns all state);
#  - it references nothing but mem* and libgcc's integer helpers;
#  - its stack per function and call graph checked as core_stack.sh does.
# Skipped when gcc-arm-none-eabi is not installed (scripts/setup.sh
# installs it).
set -u
src=${TL_SOURCE_DIR:-$(cd "$(dirname "$0")/../.." && pwd)}
cc=arm-none-eabi-gcc
for t in arm-none-eabi-gcc arm-none-eabi-size arm-none-eabi-nm arm-none-eabi-ld; do
    if ! command -v $t >/dev/null 2>&1; then
        echo "SKIP: $t is not installed (apt-get install gcc-arm-none-eabi)"
        exit 77
    fi
done
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$src/test/reliability/core_objects.inc"

# No C library: the core needs only the mem* declarations of <string.h>
# (its freestanding rule), given here, so the build proves it.
mkdir -p "$tmp/include"
cat >"$tmp/include/string.h" <<'H'
#include <stddef.h>
void *memcpy(void *d, const void *s, size_t n);
void *memmove(void *d, const void *s, size_t n);
void *memset(void *d, int c, size_t n);
int memcmp(const void *a, const void *b, size_t n);
H
flags=(-mcpu=cortex-m7 -mthumb -mfloat-abi=soft -O2 -ffunction-sections -fdata-sections
    -nostdinc -isystem "$(arm-none-eabi-gcc -print-file-name=include)" -isystem "$tmp/include")
tl_core_objects "$tmp/core" "$cc" "${flags[@]}" || exit 1
(cd "$tmp/core" && arm-none-eabi-size -t ./*.o) >"$tmp/size" || exit 1
read -r text data bss _ < <(tail -n 1 "$tmp/size")
echo "bare metal (Cortex-M7, $cc -O2): text=$text data=$data bss=$bss bytes"
sed 's/^/  /' "$tmp/size"
if [ "$data" != 0 ] || [ "$bss" != 0 ]; then
    echo "FAIL: the core holds static data (data=$data bss=$bss)"
    exit 1
fi
# What the objects still need once linked together.
arm-none-eabi-ld -r -o "$tmp/core.o" "$tmp"/core/*.o || exit 1
undef=$(arm-none-eabi-nm -u "$tmp/core.o" | awk 'NF == 2 {print $2}' | sort -u)
bad=$(printf '%s\n' "$undef" | grep -v -E '^(memset|memcpy|memmove|memcmp|__aeabi_(u?idiv(mod)?|u?ldivmod|llsl|llsr|lasr|lmul|memset[48]?|memcpy[48]?|memclr[48]?|memmove[48]?|uread[48]|uwrite[48]))$' | grep -v '^$')
echo "bare metal: references $(printf '%s\n' "$undef" | tr '\n' ' ')"
if [ -n "$bad" ]; then
    echo "FAIL: the core needs more than mem* and integer helpers: $bad"
    exit 1
fi
awk -v fn_limit=1024 -v path_limit=4096 -f "$src/test/reliability/callgraph.awk" \
    "$tmp"/core/*.su "$tmp"/core/*.ci || { echo "FAIL: see above (Cortex-M7)"; exit 1; }
echo "PASS: the core builds for a Cortex-M7: text $text bytes, no data, no bss, bounded stack, no recursion"
