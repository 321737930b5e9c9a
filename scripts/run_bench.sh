#!/usr/bin/env bash
# The vehicle loop's figures: `travlearn run --stats` for SECONDS (default
# 20) at 640 x 480 and 10 Hz on a paced test-pattern camera with a stereo
# detector's worth of points (every second pixel below the horizon), a
# cost-grid sink and a log, and prints its per-frame latency (median, max),
# tl_step's time and the share of the frame period spent outside tl_step.
#   scripts/run_bench.sh [SECONDS] [TOOL]
# TL_RUN_CODING=raw records the frames uncoded ([log] coding, docs/vehicle.md).
set -euo pipefail
secs=${1:-20}
root=$(cd "$(dirname "$0")/.." && pwd)
tool=${2:-$root/build/travlearn}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cat >"$work/bench.cfg" <<CFG
[camera]
source = pattern
fps = 10
realtime = yes
[range]
points = pattern:2
[sink]
costmap = udp:127.0.0.1:5600
[log]
path = bench.mcap
sync = none
coding = ${TL_RUN_CODING:-lossless}
[core]
image_width = 640
image_height = 480
fx = 320 px
fy = 320 px
cx = 320 px
cy = 240 px
CFG
"$tool" run --config "$work/bench.cfg" --duration "$secs" --stats
