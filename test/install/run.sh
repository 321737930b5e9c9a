#!/usr/bin/env bash
# install_consumer: install the build into a fresh prefix, then build and run
# test/install/main.c against it twice: as a CMake project with
# find_package(travlearn 0.1) + travlearn::core, and with plain
# cc $(pkg-config --cflags --libs travlearn).
#   run.sh <cmake> <build dir> <cc> [<config> [<extra C and link flags>]]
# (the extra flags: -fsanitize=... when the core was built instrumented)
set -euo pipefail
cmake=$1
build=$2
cc=$3
config=${4:-}
extra=${5:-}
here=$(cd "$(dirname "$0")" && pwd)

work=$build/install-consumer
prefix=$work/prefix
rm -rf "$work"
mkdir -p "$work"

config_args=()
if [ -n "$config" ]; then config_args=(--config "$config"); fi

echo "== cmake --install into $prefix"
"$cmake" --install "$build" --prefix "$prefix" "${config_args[@]}"

lib=$(find "$prefix" -name libtravlearn.a | head -n 1)
pc=$(find "$prefix" -name travlearn.pc | head -n 1)
for f in "$lib" "$pc" "$prefix/include/travlearn/core.h"; do
    if [ -z "$f" ] || [ ! -f "$f" ]; then
        echo "FAIL: the install lacks libtravlearn.a, travlearn.pc or include/travlearn/core.h"
        find "$prefix" -type f
        exit 1
    fi
done
for f in travlearnConfig.cmake travlearnConfigVersion.cmake travlearnTargets.cmake; do
    if [ -z "$(find "$prefix" -path "*/cmake/travlearn/$f")" ]; then
        echo "FAIL: the install lacks lib/cmake/travlearn/$f"
        exit 1
    fi
done

echo "== CMake consumer: find_package(travlearn 0.1 REQUIRED)"
"$cmake" -S "$here" -B "$work/cmake-consumer" -DCMAKE_PREFIX_PATH="$prefix" \
    -DCMAKE_C_COMPILER="$cc" -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_C_FLAGS="$extra" -DCMAKE_EXE_LINKER_FLAGS="$extra"
"$cmake" --build "$work/cmake-consumer"
"$work/cmake-consumer/tl_consumer"

echo "== pkg-config consumer"
if ! command -v pkg-config >/dev/null 2>&1; then
    echo "FAIL: pkg-config is not installed"
    exit 1
fi
export PKG_CONFIG_PATH
PKG_CONFIG_PATH=$(dirname "$pc")
flags=$(pkg-config --cflags --libs travlearn)
echo "pkg-config --cflags --libs travlearn: $flags"
# shellcheck disable=SC2086 # the flags are words
"$cc" -std=c99 -Wall -Wextra -Wpedantic -Werror $extra "$here/main.c" $flags -o "$work/pc-consumer"
"$work/pc-consumer"

echo "install_consumer: OK"
