#!/bin/bash
# Two replays of the same log give byte-identical output logs (--out), and
# the output log is a complete MCAP file `travlearn info` reads.
set -u
. "$(dirname "$0")/../lib/tool.sh"
skip_unless_golden_capacities
log=$golden_log
for out in a b; do
    # Different directories and names: neither may leak into the bytes.
    mkdir -p "$tmp/$out"
    if ! run replay "$log" --out "$tmp/$out/outputs_$out.mcap" >"$tmp/$out.txt" 2>&1; then
        echo "FAIL: replay --out exited non-zero"
        cat "$tmp/$out.txt"
        exit 1
    fi
done
if ! cmp "$tmp/a/outputs_a.mcap" "$tmp/b/outputs_b.mcap"; then
    echo "FAIL: two replays wrote different output logs"
    exit 1
fi
run info "$tmp/a/outputs_a.mcap" >"$tmp/info.txt" 2>&1
for want in "state:       complete" "/travlearn/costmap" "nav_msgs/msg/OccupancyGrid" \
            "/travlearn/classified" "sensor_msgs/msg/Image" "/travlearn/stats"; do
    if ! grep -q "$want" "$tmp/info.txt"; then
        echo "FAIL: info on the output log lacks '$want'"
        cat "$tmp/info.txt"
        exit 1
    fi
done
echo "PASS: two replays gave identical output logs ($(wc -c <"$tmp/a/outputs_a.mcap") bytes)"
