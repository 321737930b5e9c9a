#!/usr/bin/env bash
# install_consumer: install a build into a fresh prefix, then build and run
# outside programs against it, as a user would: test/install/main.c
# against travlearn::core, and (when the build has the port layer)
# port_main.c and the README's controller loop against travlearn::port,
# each as a CMake project (find_package(travlearn 0.1 [COMPONENTS port]))
# and with plain cc $(pkg-config --cflags --libs travlearn[-port]).
#   run.sh <cmake> <build dir> <cc> [<config> [<extra C and link flags>
#          [<toolchain file> <emulator command>]]]
# (extra flags: -fsanitize=... when the build was instrumented; a toolchain
# file builds the consumers for that target and runs them under the
# emulator: test/install/cross.sh does that for aarch64)
set -euo pipefail
cmake=$1
build=$2
cc=$3
config=${4:-}
extra=${5:-}
toolchain=${6:-}
emulator=${7:-}
here=$(cd "$(dirname "$0")" && pwd)
src=$(cd "$here/../.." && pwd)

work=$build/install-consumer
prefix=$work/prefix
rm -rf "$work"
mkdir -p "$work"

config_args=()
if [ -n "$config" ]; then config_args=(--config "$config"); fi
cross_args=()
if [ -n "$toolchain" ]; then cross_args=(-DCMAKE_TOOLCHAIN_FILE="$toolchain"); fi
# shellcheck disable=SC2086 # the emulator command is words
run_prog() { $emulator "$@"; }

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
port=0
if [ -n "$(find "$prefix" -name libtravlearn_log.a)" ]; then
    port=1
    libdir=$(dirname "$lib")
    for s in common mcap log opencv vehicle import; do
        if [ ! -f "$libdir/libtravlearn_$s.a" ]; then
            echo "FAIL: the install has the port layer but not libtravlearn_$s.a"
            exit 1
        fi
    done
    for h in log.h mcap.h nmea.h vehicle.h port.h image.h run.h; do
        if [ ! -f "$prefix/include/travlearn/$h" ]; then
            echo "FAIL: the install lacks include/travlearn/$h"
            exit 1
        fi
    done
    if [ ! -f "$(dirname "$pc")/travlearn-port.pc" ]; then
        echo "FAIL: the install has the port layer but not travlearn-port.pc"
        exit 1
    fi
fi

# The README's controller loop, between its markers, as a program of its own.
controller=""
if [ $port -eq 1 ]; then
    controller=$work/controller.c
    sed -n '/<!-- controller-loop:begin -->/,/<!-- controller-loop:end -->/p' "$src/README.md" |
        sed '1,/^```c$/d;/^```$/,$d' >"$controller"
    if [ ! -s "$controller" ]; then
        echo "FAIL: README.md has no controller loop between its markers"
        exit 1
    fi
    echo "== the README's controller loop ($(wc -l <"$controller") lines)"
    cat "$controller"
fi

echo "== CMake consumer: find_package(travlearn 0.1 REQUIRED) + travlearn::core"
"$cmake" -S "$here" -B "$work/cmake-consumer" -DCMAKE_PREFIX_PATH="$prefix" \
    -DCMAKE_C_COMPILER="$cc" -DCMAKE_BUILD_TYPE=Release "${cross_args[@]}" \
    -DCMAKE_C_FLAGS="$extra" -DCMAKE_EXE_LINKER_FLAGS="$extra"
"$cmake" --build "$work/cmake-consumer"
run_prog "$work/cmake-consumer/tl_consumer"

if [ $port -eq 1 ]; then
    echo "== CMake consumer: find_package(travlearn 0.1 REQUIRED COMPONENTS port) + travlearn::port"
    "$cmake" -S "$here" -B "$work/cmake-port-consumer" -DCMAKE_PREFIX_PATH="$prefix" \
        -DCMAKE_C_COMPILER="$cc" -DCMAKE_BUILD_TYPE=Release "${cross_args[@]}" \
        -DTL_CONSUMER_PORT=ON -DTL_CONTROLLER_SOURCE="$controller" \
        -DCMAKE_C_FLAGS="$extra" -DCMAKE_CXX_FLAGS="$extra" -DCMAKE_EXE_LINKER_FLAGS="$extra"
    "$cmake" --build "$work/cmake-port-consumer"
    run_prog "$work/cmake-port-consumer/tl_port_consumer" "$work/cmake-consumer.mcap"
    if [ ! -s "$work/cmake-consumer.mcap" ]; then
        echo "FAIL: the port consumer wrote no log"
        exit 1
    fi
fi

echo "== pkg-config consumers"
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
run_prog "$work/pc-consumer"
if [ $port -eq 1 ]; then
    flags=$(pkg-config --cflags --libs travlearn-port)
    echo "pkg-config --cflags --libs travlearn-port: $flags"
    # shellcheck disable=SC2086 # the flags are words
    "$cc" -std=c99 -Wall -Wextra -Wpedantic -Werror $extra "$here/port_main.c" $flags \
        -o "$work/pc-port-consumer"
    run_prog "$work/pc-port-consumer" "$work/pc-consumer.mcap"
    # shellcheck disable=SC2086
    "$cc" -std=c99 -Wall -Wextra -Wpedantic -Werror $extra "$controller" $flags \
        -o "$work/pc-controller"
fi

echo "install_consumer: OK (port layer: $([ $port -eq 1 ] && echo yes || echo no))"
