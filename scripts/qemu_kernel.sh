#!/usr/bin/env bash
# Unpack Debian's own kernel and its four CAN modules for the SocketCAN test
# under qemu-system (test/port/vehicle/socketcan_qemu.sh; see
# ../shared/notes/socketcan-under-qemu.md). The kernel is not installed,
# only downloaded (apt-get download) and unpacked:
#   scripts/qemu_kernel.sh [DIR]
# DIR defaults to $TL_QEMU_KERNEL_DIR, else ~/.cache/travlearn/qemu-kernel
# (where the test looks). Safe to re-run: does nothing when DIR is complete.
set -euo pipefail
dir=${1:-${TL_QEMU_KERNEL_DIR:-${XDG_CACHE_HOME:-$HOME/.cache}/travlearn/qemu-kernel}}
mods="can can-raw can-dev vcan"

complete() {
    ls "$dir"/vmlinuz-* >/dev/null 2>&1 || return 1
    for m in $mods; do [ -f "$dir/$m.ko" ] || return 1; done
}
if complete; then
    echo "qemu_kernel: $dir is complete"
    exit 0
fi
for t in apt-get apt-cache dpkg-deb tar; do
    command -v $t >/dev/null || { echo "qemu_kernel: $t is missing" >&2; exit 1; }
done
# linux-image-amd64 depends on the current kernel package, linux-image-$KVER.
pkg=$(apt-cache depends linux-image-amd64 | awk '/Depends: linux-image-[0-9]/ {print $2; exit}')
if [ -z "$pkg" ]; then
    echo "qemu_kernel: apt-cache knows no linux-image-amd64 (run apt-get update)" >&2
    exit 1
fi
kver=${pkg#linux-image-}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "qemu_kernel: downloading $pkg"
(cd "$work" && apt-get download "$pkg" >/dev/null)
mkdir -p "$work/x" "$dir"
dpkg-deb --fsys-tarfile "$work"/"$pkg"_*.deb |
    tar -x -C "$work/x" --wildcards "./boot/vmlinuz-$kver" \
        '*/kernel/net/can/can.ko' '*/kernel/net/can/can-raw.ko' \
        '*/kernel/drivers/net/can/dev/can-dev.ko' '*/kernel/drivers/net/can/vcan.ko'
cp "$work/x/boot/vmlinuz-$kver" "$dir/"
for m in $mods; do
    f=$(find "$work/x" -name "$m.ko" | head -n 1)
    [ -n "$f" ] || { echo "qemu_kernel: $pkg has no $m.ko" >&2; exit 1; }
    cp "$f" "$dir/"
done
echo "qemu_kernel: $dir has vmlinuz-$kver and $mods"
