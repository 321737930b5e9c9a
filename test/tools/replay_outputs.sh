#!/bin/bash
# Two replays of the same log give byte-identical output logs (--out, also
# with --with-inputs, and the --map-out map), the output log is a complete
# MCAP file `travlearn info` reads with every Foxglove and nav2 channel, and
# the map is a map_server PGM + YAML in raw mode.
set -u
. "$(dirname "$0")/../lib/tool.sh"
skip_unless_golden_capacities
log=$golden_log
for out in a b; do
    # Different directories and names: neither may leak into the bytes.
    mkdir -p "$tmp/$out"
    if ! run replay "$log" --out "$tmp/$out/outputs_$out.mcap" >"$tmp/$out.txt" 2>&1 ||
        ! run replay "$log" --out "$tmp/$out/all_$out.mcap" --with-inputs \
            --map-out "$tmp/$out/map" >>"$tmp/$out.txt" 2>&1; then
        echo "FAIL: replay --out exited non-zero"
        cat "$tmp/$out.txt"
        exit 1
    fi
done
for f in outputs_ all_; do
    if ! cmp "$tmp/a/${f}a.mcap" "$tmp/b/${f}b.mcap"; then
        echo "FAIL: two replays wrote different output logs (${f}*.mcap)"
        exit 1
    fi
done
for f in map.pgm map.yaml; do
    if ! cmp "$tmp/a/$f" "$tmp/b/$f"; then
        echo "FAIL: two replays wrote different maps ($f)"
        exit 1
    fi
done
if ! grep -q '^mode: raw$' "$tmp/a/map.yaml" || ! grep -q '^image: map.pgm$' "$tmp/a/map.yaml" ||
        [ "$(head -c 2 "$tmp/a/map.pgm")" != "P5" ]; then
    echo "FAIL: --map-out did not write a raw-mode map_server map"
    cat "$tmp/a/map.yaml"
    exit 1
fi
grep -q "wrote $tmp/a/map.pgm and $tmp/a/map.yaml" "$tmp/a.txt" || { cat "$tmp/a.txt"; echo "FAIL: no map line"; exit 1; }
run info "$tmp/a/outputs_a.mcap" >"$tmp/info.txt" 2>&1
for want in "state:       complete" "/travlearn/costmap" "nav_msgs/msg/OccupancyGrid" \
            "/travlearn/classified" "sensor_msgs/msg/Image" "/travlearn/stats"; do
    if ! grep -q "$want" "$tmp/info.txt"; then
        echo "FAIL: info on the output log lacks '$want'"
        cat "$tmp/info.txt"
        exit 1
    fi
done
# With the inputs: every output channel and the inputs' standard messages.
run info "$tmp/a/all_a.mcap" >"$tmp/info_all.txt" 2>&1
for want in "state:       complete" "/tf_static " "/tf " "tf2_msgs/msg/TFMessage" \
            "/travlearn/camera_info" "sensor_msgs/msg/CameraInfo" "/travlearn/costmap_raw" \
            "nav2_msgs/msg/Costmap" "/travlearn/class_ids" "/travlearn/class_colors" \
            "/camera/image" "/camera/camera_info" "/stereo/points" "/vehicle/pose"; do
    if ! grep -q -- "$want" "$tmp/info_all.txt"; then
        echo "FAIL: info on the --with-inputs output log lacks '$want'"
        cat "$tmp/info_all.txt"
        exit 1
    fi
done
if grep -q "/camera/image" "$tmp/info.txt"; then
    echo "FAIL: without --with-inputs the output log holds /camera/image"
    exit 1
fi
# --map-out never writes over an input: here the log itself is map.pgm.
cp "$log" "$tmp/same.pgm"
run replay "$tmp/same.pgm" --map-out "$tmp/same" >"$tmp/o.txt" 2>&1
rc=$?
if [ $rc -ne 1 ] || ! grep -q "same file" "$tmp/o.txt" || ! cmp -s "$log" "$tmp/same.pgm" ||
        [ -e "$tmp/same.yaml" ]; then
    echo "FAIL: --map-out over the input log: exit $rc"
    cat "$tmp/o.txt"
    exit 1
fi
run replay "$log" --with-inputs >"$tmp/o.txt" 2>&1
rc=$?
if [ $rc -ne 2 ] || ! grep -q "with-inputs needs --out" "$tmp/o.txt"; then
    echo "FAIL: --with-inputs without --out: exit $rc"
    cat "$tmp/o.txt"
    exit 1
fi
echo "PASS: two replays gave identical output logs ($(wc -c <"$tmp/a/outputs_a.mcap") bytes)"
