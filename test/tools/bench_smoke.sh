#!/bin/bash
# `travlearn bench` runs and prints what the README promises: the state's
# size against its budget, a full model table, a row per stage and the
# machine-readable line per size. A smoke test of the tool only: it never
# judges the times (numbers come from the benchmark, not from tests).
set -u
. "$(dirname "$0")/../lib/tool.sh"
fail() { echo "FAIL: $*"; cat "$tmp/out"; exit 1; }
run bench --frames 3 --rounds 2 --size 320x240 >"$tmp/out" 2>&1 || fail "bench exited $?"
grep -Eq '^sizeof\(tl_state_t\) = [0-9]+ bytes \(budget [0-9]+\)' "$tmp/out" || fail "no state size"
grep -Eq '^320x240: 256 models' "$tmp/out" || fail "the model table was not full"
for stage in scroll learn experience features match smooth project output; do
    grep -Eq "^  $stage +[0-9.]+ +[0-9.]+ +[0-9.]+ ms/frame" "$tmp/out" || fail "no $stage stage"
done
grep -Eq '^  step +[0-9.]+ +[0-9.]+ +[0-9.]+ ms' "$tmp/out" || fail "no step line"
grep -Eq '^  worst frame [0-9.]+ ms = [0-9.]+ x the median' "$tmp/out" || fail "no worst frame"
grep -Eq '^  features of the whole image \(300 windows\)' "$tmp/out" || fail "no whole-image features"
grep -Eq '^machine: load average' "$tmp/out" || fail "no load average"
grep -Eq '^size=320x240 median_ms=[0-9]+\.[0-9]+ max_ms=[0-9]+\.[0-9]+ min_round_median_ms=[0-9]+\.[0-9]+$' "$tmp/out" || fail "no size= line"
run bench --size 99999x1 >"$tmp/bad" 2>&1 && fail "a bad --size was accepted"
grep -q -- "--size needs WxH" "$tmp/bad" || { cat "$tmp/bad"; fail "no message for a bad --size"; }
# 2^32 + 16 wrapped to 16 under sscanf's %u and ran a 16x16 bench
run bench --frames 1 --size 4294967312x16 >"$tmp/bad" 2>&1 && fail "--size 4294967312x16 was accepted"
grep -q -- "--size needs WxH" "$tmp/bad" || { cat "$tmp/bad"; fail "no message for a too large --size"; }
run bench --rounds 0 >"$tmp/bad" 2>&1 && fail "--rounds 0 was accepted"
grep -q -- "bad --rounds '0'" "$tmp/bad" || { cat "$tmp/bad"; fail "no message for a bad --rounds"; }
echo "PASS: bench printed the state size, a full table, every stage, the step, the worst frame and the size= line"
