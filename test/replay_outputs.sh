#!/bin/bash
# Two replays of the same log give byte-identical output logs (--out), and
# the output log is a complete MCAP file `travlearn info` reads.
set -u
src=${TL_SOURCE_DIR:-$(cd "$(dirname "$0")/.." && pwd)}
tool=${TL_TOOL:-}
if [ -z "$tool" ] || [ ! -x "$tool" ]; then
    echo "SKIP: the travlearn tool is not built (TL_TOOL unset)"
    exit 77
fi
run() { ${TL_EMULATOR:-} "$tool" "$@"; }

log=$src/test/golden/scenario8.mcap
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
if run info "$log" | grep -q "DIFFER from this build"; then
    echo "SKIP: this build's capacities differ from the golden log's"
    exit 77
fi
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
