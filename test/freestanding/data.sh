#!/usr/bin/env bash
# No global or static mutable data in the core: every object of the archive
# must have empty .data/.bss (and their small/thread-local variants).
# Read-only tables (.rodata, .data.rel.ro: constant after relocation) are fine.
#   data.sh <objdump> <libtravlearn.a> [--sanitizer]
# A sanitizer build adds its own instrumentation data, so it is skipped.
set -u
objdump=${1:-}
archive=${2:-}
if [ "${3:-}" = "--sanitizer" ]; then
    echo "SKIP: sanitizer instrumentation adds mutable data; checked in the plain build"
    exit 77
fi
if [ -z "$objdump" ] || ! command -v "$objdump" >/dev/null 2>&1; then
    echo "SKIP: no objdump tool (binutils) found: '$objdump'"
    exit 77
fi
if [ ! -f "$archive" ]; then
    echo "FAIL: core archive '$archive' does not exist (build first)"
    exit 1
fi
headers=$("$objdump" -h "$archive") || { echo "FAIL: $objdump cannot read $archive"; exit 1; }

# objdump -h: "<member>:     file format ..." then "Idx Name Size ..." rows.
result=$(printf '%s\n' "$headers" | awk '
    /[[:space:]]file format / { member = $1; sub(/:$/, "", member); members++; next }
    $1 ~ /^[0-9]+$/ && NF >= 3 {
        name = $2; size = $3
        if (name ~ /^\.(data|bss|sdata|sbss|tdata|tbss)(\.|$)/ && name !~ /^\.data\.rel\.ro/ \
            && size !~ /^0+$/) {
            printf "FAIL: %s has %s of 0x%s bytes (mutable static data)\n", member, name, size
            bad++
        }
    }
    END { printf "members=%d bad=%d\n", members, bad }')
printf '%s\n' "$result" | grep '^FAIL' || true
members=$(printf '%s\n' "$result" | sed -n 's/^members=\([0-9]*\) .*/\1/p')
bad=$(printf '%s\n' "$result" | sed -n 's/.* bad=\([0-9]*\)$/\1/p')
if [ "${members:-0}" -eq 0 ]; then
    echo "FAIL: $objdump found no objects in $archive"
    exit 1
fi
if [ "${bad:-0}" -ne 0 ]; then
    echo "freestanding_data: $bad object(s) with mutable static data"
    exit 1
fi
echo "freestanding_data: OK ($members objects, no .data/.bss)"
