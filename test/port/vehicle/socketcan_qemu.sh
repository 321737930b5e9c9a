#!/bin/bash
# SocketCAN (port/vehicle/socketcan.c) against a real kernel. The build machines'
# kernel has no CAN (socket(AF_CAN) fails with EAFNOSUPPORT), so this boots
# a Debian kernel under qemu-system-x86_64 (software emulation), brings up
# vcan0 and runs test/socketcan_vcan.c in it (../shared/notes/
# socketcan-under-qemu.md). It needs, and otherwise skips:
#   qemu-system-x86_64, busybox (static), cpio, gcc with static libc, an
#   x86_64 host (scripts/setup.sh installs qemu-system-x86, busybox-static
#   and cpio), and a folder holding vmlinuz-* and can.ko, can-raw.ko,
#   can-dev.ko, vcan.ko of that kernel: TL_QEMU_KERNEL_DIR, else
#   ~/.cache/travlearn/qemu-kernel, where scripts/qemu_kernel.sh (run by
#   setup.sh) unpacks Debian's linux-image-$KVER as the note says.
# The guest runs socketcan_vcan.c (the reader, its filters, error frames and
# overflow count, the vehicle loop's bumper source on vcan0) and
# socketcan_run.c (the vehicle loop itself with live bumpers, its log read
# back and verified).
set -u
src=${TL_SOURCE_DIR:-$(cd "$(dirname "$0")/../../.." && pwd)}
kdir=${TL_QEMU_KERNEL_DIR:-${XDG_CACHE_HOME:-$HOME/.cache}/travlearn/qemu-kernel}

skip() { echo "SKIP: $*"; exit 77; }
[ "$(uname -m)" = x86_64 ] || skip "not an x86_64 host"
[ -d "$kdir" ] || skip "no kernel folder $kdir (run scripts/qemu_kernel.sh, or set TL_QEMU_KERNEL_DIR)"
for t in qemu-system-x86_64 busybox cpio gcc gzip; do
    command -v "$t" >/dev/null || skip "$t is not installed"
done
bb=$(command -v busybox)
if ldd "$bb" >/dev/null 2>&1; then
    skip "busybox is dynamically linked (install busybox-static)"
fi
kernel=$(find "$kdir" -name 'vmlinuz*' -type f | head -n 1)
[ -n "$kernel" ] || skip "no vmlinuz-* in $kdir"
mods=""
for m in can can-raw can-dev vcan; do
    f=$(find "$kdir" -name "$m.ko" -type f | head -n 1)
    [ -n "$f" ] || skip "no $m.ko in $kdir"
    mods="$mods $f"
done
bios=/usr/share/qemu/qboot.rom
[ -f "$bios" ] || skip "no $bios"

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
root=$tmp/root
mkdir -p "$root/bin" "$root/dev" "$root/proc" "$root/sys" "$root/mod"
cp "$bb" "$root/bin/busybox"
for f in $mods; do cp "$f" "$root/mod/"; done
# The reader's test (few sources), then the vehicle loop's (the whole port
# layer but OpenCV, and the core).
cc() { gcc -std=c99 -static -O1 -I"$src/include" -I"$src/src" -I"$src/port/vehicle/live" "$@"; }
if ! cc "$src/test/port/vehicle/socketcan_vcan.c" "$src/port/vehicle/socketcan.c" \
        "$src/port/vehicle/live/can_source.c" "$src/port/vehicle/bumper_can.c" \
        "$src/port/vehicle/candump.c" "$src/port/common/file_read.c" \
        "$src/port/common/msg.c" "$src/port/common/numbers.c" "$src/src/tl_trig.c" -lm \
        -o "$root/bin/socketcan_vcan" 2>"$tmp/cc.log"; then
    if grep -q "cannot find -lc\|cannot find -lm" "$tmp/cc.log"; then
        skip "no static libc"
    fi
    echo "FAIL: building the guest test failed"
    cat "$tmp/cc.log"
    exit 1
fi
port_sources=$(ls "$src"/port/common/*.c "$src"/port/mcap/*.c "$src"/port/codec/*.c \
    "$src"/port/log/*.c "$src"/port/vehicle/*.c "$src"/port/vehicle/live/*.c \
    "$src/port/opencv/cv_none.c")
core_sources=$(find "$src/src" -name '*.c')
# shellcheck disable=SC2086 # lists of files
if ! cc -I"$src/port/mcap" -I"$src/port/codec" -I"$src/port/log" -I"$src/port/vehicle" \
        "$src/test/port/vehicle/socketcan_run.c" $port_sources $core_sources -lm \
        -o "$root/bin/socketcan_run" 2>"$tmp/cc.log"; then
    echo "FAIL: building the guest's vehicle loop failed"
    cat "$tmp/cc.log"
    exit 1
fi
cat >"$root/init" <<'EOF'
#!/bin/busybox sh
/bin/busybox --install -s /bin
mount -t proc proc /proc
mount -t sysfs sys /sys
mount -t devtmpfs dev /dev
for m in can can-raw can-dev vcan; do
    insmod /mod/$m.ko || echo "insmod $m.ko failed"
done
ip link add dev vcan0 type vcan && ip link set vcan0 up
mkdir -p /tmp
/bin/socketcan_vcan
a=$?
/bin/socketcan_run
b=$?
if [ $a -eq 0 ] && [ $b -eq 0 ]; then v='\001'; else v='\002'; fi
# isa-debug-exit: qemu exits with (byte << 1) | 1: 3 = pass, 5 = fail.
printf "$v" | dd of=/dev/port bs=1 seek=244 2>/dev/null
poweroff -f
EOF
chmod +x "$root/init"
(cd "$root" && find . | cpio -o -H newc 2>/dev/null | gzip -1 >"$tmp/initrd.gz")

# no_timer_check: on a loaded host the emulated clock is slow enough for the
# kernel's IO-APIC timer check to fail and panic ("IO-APIC + timer doesn't
# work"); a boot with no verdict (a panic exits 0) is tried once more.
for attempt in 1 2; do
    timeout 300 qemu-system-x86_64 -accel tcg -m 512M -smp 1 -nographic -no-reboot -nodefaults \
        -serial stdio -display none -bios "$bios" \
        -device isa-debug-exit,iobase=0xf4,iosize=0x04 \
        -kernel "$kernel" -initrd "$tmp/initrd.gz" \
        -append "console=ttyS0 quiet panic=-1 no_timer_check rdinit=/init" >"$tmp/console" 2>&1
    rc=$?
    [ $rc -eq 0 ] && [ $attempt -eq 1 ] && { echo "(no verdict from the first boot; booting again)"; continue; }
    break
done
grep -E '^(ok|FAIL|  |SOCKETCAN|RUN)' "$tmp/console"
case $rc in
3) echo "PASS: SocketCAN on vcan0 in a qemu guest"; exit 0 ;;
5) echo "FAIL: see above"; exit 1 ;;
124) echo "FAIL: qemu timed out"; tail -n 30 "$tmp/console"; exit 1 ;;
*) echo "FAIL: no verdict from the guest (qemu exit $rc)"; tail -n 30 "$tmp/console"; exit 1 ;;
esac
