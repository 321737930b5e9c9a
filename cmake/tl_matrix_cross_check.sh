#!/bin/bash
# The cross check of one matrix target (run by cmake/tl_determinism_build.cmake):
#   TL_HOST_TOOL=<x86_64 travlearn> TL_TOOL=<target travlearn> [TL_EMULATOR="qemu-s390x -L ..."]
#   bash tl_matrix_cross_check.sh WORKDIR
# 1. A log and its ground truth written by the x86_64 tool (`travlearn sim`
#    with fixed arguments, small) verify on the target: `replay --verify`
#    recomputes every frame's digests there and compares them with the ones
#    x86_64 recorded.
# 2. The same simulation run on the target gives byte-identical files (log
#    and ground-truth CSV): the simulator's floating point, the renderer,
#    the CDR/MCAP writer and the CSV writer agree bit for bit, whatever the
#    byte order, word size or FPU (x87 on i686).
# 3. The target's log verifies on x86_64 too.
# Exit 0 all passed, 1 a difference (named), 77 this build's capacities
# differ from the host tool's (nothing to compare).
set -u
work=${1:?usage: tl_matrix_cross_check.sh WORKDIR}
host=${TL_HOST_TOOL:?TL_HOST_TOOL is not set}
tool=${TL_TOOL:?TL_TOOL is not set}
emu=${TL_EMULATOR:-}
run() { $emu "$tool" "$@"; }

# Fixed and small: 6 frames of 160 x 120, every kind of input (obstacles, a
# bumper hit in the barrier scenario) and the ground-truth writer.
sim_args=(sim --scenario barrier --seed 7 --frames 6 --size 160x120)

fail() {
    echo "FAIL: $*"
    exit 1
}

rm -rf "$work"
mkdir -p "$work/host" "$work/target" || fail "cannot create $work"
# Same relative names in both folders, so nothing path-dependent can differ.
(cd "$work/host" && "$host" "${sim_args[@]}" --out run.mcap --gt truth.csv >sim.out 2>&1) ||
    { cat "$work/host/sim.out"; fail "the x86_64 simulation failed"; }
(cd "$work/target" && run "${sim_args[@]}" --out run.mcap --gt truth.csv >sim.out 2>&1) ||
    { cat "$work/target/sim.out"; fail "the simulation on the target failed"; }

if run info "$work/host/run.mcap" 2>&1 | grep -q "DIFFER from this build"; then
    echo "SKIP: the target's capacities differ from the x86_64 tool's"
    exit 77
fi

run replay "$work/host/run.mcap" --verify >"$work/verify.out" 2>&1
rc=$?
[ $rc -eq 0 ] || { cat "$work/verify.out"; fail "the x86_64 log does not verify on the target (exit $rc)"; }
n=$(grep -c '^frame ' "$work/verify.out")
[ "$n" -eq 6 ] || { cat "$work/verify.out"; fail "the target replayed $n frames of the x86_64 log, not 6"; }

cmp "$work/host/run.mcap" "$work/target/run.mcap" ||
    fail "the simulated log differs between x86_64 and the target"
cmp "$work/host/truth.csv" "$work/target/truth.csv" ||
    fail "the simulated ground truth differs between x86_64 and the target"

"$host" replay "$work/target/run.mcap" --verify >"$work/verify-host.out" 2>&1 ||
    { cat "$work/verify-host.out"; fail "the target's log does not verify on x86_64"; }

echo "PASS: the x86_64 log verifies on the target ($n frames); the same simulation gave" \
    "byte-identical logs ($(wc -c <"$work/host/run.mcap") bytes) and ground truth" \
    "($(wc -l <"$work/host/truth.csv") lines)"
