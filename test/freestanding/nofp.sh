#!/usr/bin/env bash
# No floating point in the core: compile every src/**/*.c with -mgeneral-regs-only,
# which makes any floating-point type or operation a compile error (gcc on
# x86-64, aarch64 and arm). Compilers that do not accept the flag are skipped;
# if none does, the whole test is skipped (exit 77).
#   nofp.sh <repo> <cc>... [-- <extra flags, e.g. -DTL_MAP_SIZE=400>]
set -u
repo=$1; shift
compilers=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do compilers+=("$1"); shift; done
[ $# -gt 0 ] && shift
extra=("$@")

shopt -s nullglob globstar
sources=("$repo"/src/**/*.c)
if [ ${#sources[@]} -eq 0 ]; then
    echo "SKIP: $repo/src has no .c files"
    exit 77
fi

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo 'int tl_probe(int x) { return x + 1; }' > "$work/probe.c"

checked=0
failed=0
for cc in "${compilers[@]}"; do
    if ! "$cc" -mgeneral-regs-only -c "$work/probe.c" -o "$work/probe.o" 2>/dev/null; then
        echo "note: $cc does not support -mgeneral-regs-only; not used"
        continue
    fi
    checked=$((checked + 1))
    rejected=0
    for src in "${sources[@]}"; do
        if ! "$cc" -std=c99 -ffreestanding -mgeneral-regs-only -O2 \
                -I"$repo/include" -I"$repo/src" "${extra[@]}" \
                -c "$src" -o "$work/out.o" 2>"$work/err"; then
            echo "FAIL: $cc -mgeneral-regs-only rejects ${src#"$repo"/} (floating point in the core?):"
            head -n 20 "$work/err"
            rejected=$((rejected + 1))
        fi
    done
    failed=$((failed + rejected))
    echo "$cc: $((${#sources[@]} - rejected)) of ${#sources[@]} core sources compile with -mgeneral-regs-only"
done

if [ $checked -eq 0 ]; then
    echo "SKIP: no compiler supporting -mgeneral-regs-only (need gcc for x86-64 or aarch64)"
    exit 77
fi
if [ $failed -ne 0 ]; then
    echo "freestanding_nofp: $failed compile(s) failed"
    exit 1
fi
echo "freestanding_nofp: OK ($checked compiler(s))"
