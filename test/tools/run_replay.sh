#!/bin/bash
# The log `travlearn run` recorded on every live source (check_run_live
# keeps a copy as $TL_BUILD_DIR/run_live.mcap) verifies bit-exactly with
# `travlearn replay --verify`: natively here, and built for aarch64 under
# qemu-user from ctest (run_replay_aarch64, which runs this script with
# TL_EMULATOR set). Skips when that log is not there (the live test skipped).
set -u
. "$(dirname "$0")/../lib/tool.sh"
log=${TL_RUN_LOG:-${TL_BUILD_DIR:-}/run_live.mcap}
if [ ! -s "$log" ]; then
    echo "SKIP: no log from travlearn run at $log (check_run_live did not run or skipped)"
    exit 77
fi
run replay "$log" --verify >"$tmp/out" 2>"$tmp/err"
rc=$?
if [ $rc -ne 0 ]; then
    echo "FAIL: replay --verify of $log exited $rc"
    cat "$tmp/out" "$tmp/err"
    exit 1
fi
n=$(grep -c '^frame ' "$tmp/out")
if ! grep -q "verified $n frames: digests equal the log" "$tmp/out" || [ "$n" -lt 10 ]; then
    echo "FAIL: not every frame of $log verified"
    tail -n 5 "$tmp/out"
    exit 1
fi
echo "PASS: $n frames of the live run verified${TL_EMULATOR:+ under $TL_EMULATOR}"
