#!/usr/bin/env bash
# Set up a Debian 12 machine for travlearn, build it and run the demo:
#   ./scripts/setup.sh
# Installs the apt packages that are missing (as root, or through sudo),
# the test/interop npm packages, configures build/ (Release, warnings as
# errors, tests on) and builds it. Safe to re-run: it installs only what is
# missing and rebuilds incrementally.
set -euo pipefail

root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
export DEBIAN_FRONTEND=noninteractive

packages=(
    build-essential cmake clang pkg-config binutils    # toolchain
    ca-certificates                                    # npm registry over https
    check libsubunit-dev                               # unit tests (Check)
    libopencv-dev                                      # image I/O in the port layer
    libxcb1-dev                                        # the label window notices being destroyed
    gstreamer1.0-plugins-base                          # camera from a GStreamer pipeline (test)
    libzstd-dev liblz4-dev                             # compressed MCAP chunks (ROS 2 bags)
    qemu-user                                          # running cross builds
    qemu-system-x86 busybox-static cpio                # SocketCAN on a real kernel (vcan)
    gcc-aarch64-linux-gnu libc6-dev-arm64-cross
    gcc-arm-linux-gnueabihf libc6-dev-armhf-cross
    gcc-riscv64-linux-gnu libc6-dev-riscv64-cross
    gcc-i686-linux-gnu libc6-dev-i386-cross            # 32-bit x86 (x87) matrix target
    gcc-s390x-linux-gnu libc6-dev-s390x-cross          # big-endian matrix targets
    gcc-powerpc-linux-gnu libc6-dev-powerpc-cross
    gcc-arm-none-eabi                                  # the core on bare metal (Cortex-M7)
    cppcheck clang-tidy                                # static analysis (ctest)
    valgrind                                           # instruction counts (scripts/callgrind.sh, a benchmark)
    xvfb xdotool chromium                              # GUI and browser tests
    nodejs npm                                         # interop tests
    parallel                                           # many logs on many machines (README; test/tools/parallel_eval.sh)
)

installed() {
    dpkg -s "$1" 2>/dev/null | grep -q '^Status: install ok installed'
}

missing=()
for p in "${packages[@]}"; do
    if installed "$p"; then continue; fi
    # A nodejs from another Debian source (e.g. NodeSource) bundles npm, and
    # Debian's npm package would conflict with it.
    if [ "$p" = npm ] && command -v npm >/dev/null 2>&1; then continue; fi
    missing+=("$p")
done

if [ ${#missing[@]} -gt 0 ]; then
    echo "setup: installing ${missing[*]}"
    if [ "$(id -u)" -eq 0 ]; then
        as_root=()
    elif command -v sudo >/dev/null 2>&1; then
        as_root=(sudo)
    else
        echo "setup: need root to install ${missing[*]}: run as root or install sudo" >&2
        exit 1
    fi
    "${as_root[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update
    "${as_root[@]}" env DEBIAN_FRONTEND=noninteractive \
        apt-get install -y --no-install-recommends "${missing[@]}"
else
    echo "setup: all apt packages already installed"
fi

# npm packages for the interop tests (browser-side decoders), if present.
interop=$root/test/interop
if [ -f "$interop/package.json" ]; then
    stamp=$interop/node_modules/.travlearn-setup-stamp
    lock=$interop/package-lock.json
    if [ -f "$stamp" ] && [ ! "$interop/package.json" -nt "$stamp" ] \
            && { [ ! -f "$lock" ] || [ ! "$lock" -nt "$stamp" ]; }; then
        echo "setup: test/interop npm packages up to date"
    else
        echo "setup: installing test/interop npm packages"
        # Tests use the system chromium; never download a browser.
        export PUPPETEER_SKIP_DOWNLOAD=1 PUPPETEER_SKIP_CHROMIUM_DOWNLOAD=1
        if [ -f "$lock" ]; then
            (cd "$interop" && npm ci --no-audit --no-fund)
        else
            (cd "$interop" && npm install --no-audit --no-fund)
        fi
        touch "$stamp"
    fi
fi

# Debian's kernel and its CAN modules, unpacked (not installed) for the
# SocketCAN test under qemu-system; a machine without the archive's kernel
# package skips that test.
if ! "$root/scripts/qemu_kernel.sh"; then
    echo "setup: no kernel for the SocketCAN test under qemu (it will be skipped)"
fi

# Configure and build.
jobs=$(nproc 2>/dev/null || echo 2)
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release -DTL_WERROR=ON -DBUILD_TESTING=ON
cmake --build "$root/build" --parallel "$jobs"

# The demo: simulate a run, replay it, print what was learned, evaluate it.
echo "setup: running ./build/travlearn demo --dir build/demo"
"$root/build/travlearn" demo --dir "$root/build/demo"
echo "setup: done. Run the tests with ./scripts/test.sh"
