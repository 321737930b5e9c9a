#!/usr/bin/env bash
# install_consumer_aarch64: build travlearn with its port layer for aarch64
# (cmake/toolchain-aarch64.cmake, without OpenCV), install it into a prefix
# and build and run the outside programs of test/install against it with
# the same toolchain, under qemu-user (run.sh). This checks that the
# toolchain file does not hide a user's install prefix from find_package.
#   cross.sh <cmake> <work dir> <source dir>
# Skips (77) without the cross compiler or qemu-aarch64.
set -uo pipefail
cmake=$1
work=$2
src=$3
triple=aarch64-linux-gnu
for t in $triple-gcc qemu-aarch64 pkg-config; do
    if ! command -v $t >/dev/null 2>&1; then
        echo "SKIP: $t is not installed"
        exit 77
    fi
done
[ -f /usr/$triple/include/stdint.h ] || { echo "SKIP: no C library in /usr/$triple"; exit 77; }
tree=$work/install-aarch64
"$cmake" -S "$src" -B "$tree" -DCMAKE_TOOLCHAIN_FILE="$src/cmake/toolchain-aarch64.cmake" \
    -DTL_WITH_OPENCV=OFF -DBUILD_TESTING=OFF -DCMAKE_BUILD_TYPE=Release -DTL_WERROR=ON \
    >"$work/install-aarch64.configure.log" 2>&1 || {
    cat "$work/install-aarch64.configure.log"; echo "FAIL: configuring the aarch64 build"; exit 1; }
"$cmake" --build "$tree" --parallel 2 >"$work/install-aarch64.build.log" 2>&1 || {
    tail -n 40 "$work/install-aarch64.build.log"; echo "FAIL: building for aarch64"; exit 1; }
exec bash "$src/test/install/run.sh" "$cmake" "$tree" "$triple-gcc" "" "" \
    "$src/cmake/toolchain-aarch64.cmake" "qemu-aarch64 -L /usr/$triple"
