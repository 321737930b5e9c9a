#!/usr/bin/env bash
# The layering check must fail when a subsystem includes a header of a layer
# above it (or one it does not use), and pass on a tree that keeps to its
# layers. Builds two small trees with a manifest each and runs the check:
#   selftest.sh <cmake> <cmake/tl_layering.cmake>
set -u
cmake=$1
check=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# A tree of three layers: low <- mid <- high.
make_tree() {
    local root=$1
    mkdir -p "$root/low" "$root/mid" "$root/high/sub"
    printf '#include <string.h>\n#include "low.h"\n' > "$root/low/a.c"
    printf '/* low internal */\n' > "$root/low/low.h"
    printf '#include "travlearn/low.h"\n#include "travlearn/mid.h"\n' > "$root/mid/b.c"
    printf '#include "travlearn/mid.h"\n#include "travlearn/low.h"\n' > "$root/high/c.c"
    printf '#include "travlearn/high.h"\n' > "$root/high/sub/d.c"
    cat > "$root/layers.cmake" <<EOT
set(TL_SOURCE_ROOT "$root")
set(TL_LAYERS "low;mid;high")
set(TL_LAYER_low_DIR "$root/low")
set(TL_LAYER_low_HEADERS "low.h")
set(TL_LAYER_low_USES "")
set(TL_LAYER_low_SYSTEM "stddef.h;stdint.h;string.h")
set(TL_LAYER_mid_DIR "$root/mid")
set(TL_LAYER_mid_HEADERS "mid.h")
set(TL_LAYER_mid_USES "low")
set(TL_LAYER_high_DIR "$root/high")
set(TL_LAYER_high_HEADERS "high.h")
set(TL_LAYER_high_USES "mid")
EOT
}

expect() {   # expect <pass|fail> <what> <tree> [<pattern the output must hold>]
    local want=$1 what=$2 root=$3 pattern=${4:-}
    local out rc
    out=$("$cmake" -DTL_MANIFEST="$root/layers.cmake" -P "$check" 2>&1)
    rc=$?
    if [ "$want" = pass ] && [ $rc -ne 0 ]; then
        echo "FAIL: $what: the check refused a good tree:"; echo "$out"; exit 1
    fi
    if [ "$want" = fail ] && [ $rc -eq 0 ]; then
        echo "FAIL: $what: the check accepted a tree that breaks the layering:"; echo "$out"; exit 1
    fi
    if [ -n "$pattern" ] && ! grep -q -- "$pattern" <<<"$out"; then
        echo "FAIL: $what: the message does not say '$pattern':"; echo "$out"; exit 1
    fi
    echo "ok: $what"
}

make_tree "$tmp/good"
expect pass "a tree that keeps to its layers" "$tmp/good"

make_tree "$tmp/up"
printf '#include "travlearn/high.h"\n' >> "$tmp/up/low/a.c"
expect fail "the lowest layer including the highest's header" "$tmp/up" \
    "low/a.c:3: \"travlearn/high.h\" belongs to 'high', which 'low' may not use"

make_tree "$tmp/up1"
printf '#include "travlearn/high.h"\n' >> "$tmp/up1/mid/b.c"
expect fail "a layer including the header of the one above it" "$tmp/up1" "mid/b.c:3"

make_tree "$tmp/climb"
printf '#include "../mid/x.h"\n' >> "$tmp/climb/high/c.c"
expect fail "a relative include out of the folder" "$tmp/climb" "climbs out of its folder"

make_tree "$tmp/sys"
printf '#include <stdio.h>\n' >> "$tmp/sys/low/a.c"
expect fail "a system header the lowest layer may not use" "$tmp/sys" "not <stdio.h>"

make_tree "$tmp/unowned"
printf '#include "travlearn/nobody.h"\n' >> "$tmp/unowned/mid/b.c"
expect fail "a public header no subsystem owns" "$tmp/unowned" "owned by no subsystem"

make_tree "$tmp/cxx"
printf 'int x;\n' > "$tmp/cxx/mid/e.cpp"
expect fail "a C++ file other than port/opencv/cv_opencv.cpp" "$tmp/cxx" \
    "mid/e.cpp: a C++ file; the project's one C++ file is port/opencv/cv_opencv.cpp"

make_tree "$tmp/opencv"
printf '#include <opencv2/core.hpp>\n' >> "$tmp/opencv/high/c.c"
expect fail "OpenCV included outside port/opencv/cv_opencv.cpp" "$tmp/opencv" \
    "high/c.c:3: <opencv2/core.hpp>: OpenCV is included only by"

make_tree "$tmp/cycle"
sed -i 's/set(TL_LAYER_low_USES "")/set(TL_LAYER_low_USES "high")/' "$tmp/cycle/layers.cmake"
expect fail "layers that use each other in a circle" "$tmp/cycle" "uses itself"
echo "layering_selftest: OK"
