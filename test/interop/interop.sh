#!/bin/bash
# Interoperability: the official MCAP TypeScript library (@mcap/core) and
# Foxglove's ROS 2 decoder (@foxglove/rosmsg2-serialization) read logs our
# writer produced; test/interop/check_interop.js checks image sizes and
# pixels, points, poses, CAN frames, the cost grid and the classified image
# against the sidecar JSON check_log_replay writes with them.
# Needs node and `npm ci` (or `npm install`) in test/interop; skips without.
set -u
src=${TL_SOURCE_DIR:-$(cd "$(dirname "$0")/../.." && pwd)}
build=${TL_BUILD_DIR:-}
dir=$src/test/interop
if ! command -v node >/dev/null 2>&1; then
    echo "SKIP: node is not installed (the setup script installs Node.js 20)"
    exit 77
fi
for pkg in @mcap/core @foxglove/rosmsg @foxglove/rosmsg2-serialization; do
    if [ ! -d "$dir/node_modules/$pkg" ]; then
        echo "SKIP: $dir/node_modules/$pkg is missing: run 'npm ci' in $dir"
        exit 77
    fi
done
gen=$build/test/port/log/check_log_replay
if [ -z "$build" ] || [ ! -x "$gen" ]; then
    echo "SKIP: check_log_replay is not built" \
        "(TL_BUILD_DIR unset or no test/port/log/check_log_replay in it)"
    exit 77
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
if ! ${TL_EMULATOR:-} "$gen" --write-interop "$tmp" >"$tmp/gen.txt" 2>&1; then
    echo "FAIL: check_log_replay --write-interop failed"
    cat "$tmp/gen.txt"
    exit 1
fi
(cd "$dir" && node check_interop.js "$tmp")
